// compute/propagate/equinoctial.h: equinoctial orbital elements (Broucke and Cefola 1972;
// Vallado and Alfano 2015, AAS 15-537), the coordinates in which both the 3-D Nc (hall3d) and the
// two-body Monte Carlo (mc_twobody) carry an orbit-determination covariance, because an
// along-track error is then a shift along the orbit, not a step along the tangent.
#pragma once
#include <optional>

#include "compute/core/constants.h"
#include "compute/core/types.h"

namespace apsis::compute {

// E = (n [rad/s], af, ag [-], chi, psi [-], lambda_M [rad]): af + i ag = e exp(i (w + fr W)),
// chi + i psi = tan(i/2)^fr exp(i W) (chi = tan(i/2) sin W, psi = tan(i/2) cos W for fr = +1),
// lambda_M = M + w + fr W. fr = +1 is the prograde set (singular at i = 180 deg), fr = -1 the
// retrograde set (singular at i = 0). Under two-body motion only lambda_M moves, by n t.
using Equinoctial = Vector6d;

// The unit vectors f, g of the equinoctial frame (in the orbit plane; f towards the node
// direction rotated by fr W).
struct EquinoctialFrame {
  Vector3d f, g;
};
EquinoctialFrame equinoctial_frame(double chi, double psi, double fr = 1.0);

// Elements of an inertial state x = (r [m], v [m/s]) under mu [m^3/s^2]; lambda_M wrapped to
// [0, 2 pi) when `wrap`. nullopt when the orbit has none in that set: unbound (a <= 0 or e >= 1)
// or on the set's singular inclination.
std::optional<Equinoctial> equinoctial_from_cartesian(const Vector6d& x, double mu = kMuEarth,
                                                      double fr = 1.0, bool wrap = true);

// The inertial state of elements e (n > 0, af^2 + ag^2 < 1): position [m], velocity [m/s];
// Kepler's equation in the eccentric longitude by Newton's method.
Vector6d cartesian_from_equinoctial(const Equinoctial& e, double mu = kMuEarth, double fr = 1.0);

}  // namespace apsis::compute
