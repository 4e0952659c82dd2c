// compute/core/constants.h: physical constants, SI units.
#pragma once

namespace apsis::compute {

inline constexpr double kPi = 3.14159265358979323846;
// Earth's gravitational parameter [m^3/s^2] (EGM-96 / WGS-84, as CARA's Pc3D_Hall uses).
inline constexpr double kMuEarth = 3.986004418e14;
// Earth's equatorial radius [m] (WGS-84).
inline constexpr double kEarthRadius = 6378137.0;
// Earth's rotation rate [rad/s] (IERS conventional value, as Orekit's ITRF transform uses).
inline constexpr double kEarthRotationRate = 7.292115146706979e-5;
inline constexpr double kSecondsPerDay = 86400.0;

}  // namespace apsis::compute
