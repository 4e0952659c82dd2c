// compute/mav/constants.h: Mars and launch-site constants of the MAV-lite ascent model (spec
// uq-mav.md 4.1), SI units.
#pragma once
#include "compute/core/constants.h"

namespace apsis::compute {

// Mars gravitational parameter [m^3/s^2] (IAU 2009 / Konopliv 2006, poliastro GM_mars).
inline constexpr double kMuMars = 4.282837e13;
// Mars equatorial radius [m] (IAU WGCCRE 2015); the model's surface is a sphere of this radius.
inline constexpr double kMarsRadius = 3396190.0;
// Mars J2 [-] (NASA Mars fact sheet, 1960.45e-6).
inline constexpr double kMarsJ2 = 1.96045e-3;
// Mars rotation rate [rad/s] (2 pi / 24.6229 h sidereal).
inline constexpr double kMarsRotationRate = 7.0882181e-5;
// Standard gravity [m/s^2]: Isp conversion and the micro-g unit of accelerometer biases.
inline constexpr double kG0 = 9.80665;
// Mars surface gravity [m/s^2]: only the scale height of the atmosphere above 60 km.
inline constexpr double kMarsGRef = 3.71;
// Launch latitude, Jezero crater [rad] (18.44 deg).
inline constexpr double kJezeroLatitude = 18.44 * kPi / 180.0;

inline constexpr double kDeg = kPi / 180.0;  // [rad/deg]

}  // namespace apsis::compute
