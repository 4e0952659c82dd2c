// compute/core/constants.h: physical constants, SI units.
#pragma once

namespace apsis::compute {

inline constexpr double kPi = 3.14159265358979323846;
// Earth's gravitational parameter [m^3/s^2] (EGM-96 / WGS-84, as CARA's Pc3D_Hall uses).
inline constexpr double kMuEarth = 3.986004418e14;
// Earth's equatorial radius [m] (WGS-84).
inline constexpr double kEarthRadius = 6378137.0;
// Earth's second zonal harmonic J2 = -C20 [-] (EGM-96: unnormalised C20 = -sqrt(5) x
// 4.84165371736e-4, as WGS-84 quotes it; the Vallado and Orekit value).
inline constexpr double kEarthJ2 = 1.08262668e-3;
// Earth's rotation rate [rad/s] (IERS conventional value, as Orekit's ITRF transform uses).
inline constexpr double kEarthRotationRate = 7.292115146706979e-5;
inline constexpr double kSecondsPerDay = 86400.0;

}  // namespace apsis::compute
