// compute/core/covariance_bounds.h: the largest standard deviations apsis takes from a
// covariance, checked where CDMs are read (compute/ccsds) and again by mc_twobody for inputs
// that come by other ways.
#pragma once
#include "compute/core/constants.h"

namespace apsis::compute {

// [m, m/s]: 10 Earth radii in position, 100 km/s (nine times the escape speed at the Earth's
// surface) in velocity. An error beyond these is no orbit determination of a tracked object,
// and it is not harmless: a 1e300 term made mc_twobody search wild orbits for minutes (issue
// 15, item 3).
inline constexpr double kMaxPositionSigma = 10 * kEarthRadius;
inline constexpr double kMaxVelocitySigma = 1e5;

}  // namespace apsis::compute
