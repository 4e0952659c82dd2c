// compute/pc/hall3d_elements.h: the equinoctial elements 3-D Nc works in (Hall 2021): mean motion,
// eccentricity and inclination vectors, mean longitude (Vallado & Alfano 2015, AAS 15-537,
// prograde set), with two-body motion and its exact Jacobian.
#pragma once
#include <optional>

#include "compute/core/constants.h"
#include "compute/core/types.h"

namespace apsis::compute {

// E = (n [rad/s], af, ag [-], chi, psi [-], lambda_M [rad]): af + i ag = e exp(i (w + W)),
// chi + i psi = tan(i/2) exp(i W) (chi = tan(i/2) sin W, psi = tan(i/2) cos W), lambda_M = M + w +
// W. Under two-body motion only lambda_M moves: lambda_M(t) = lambda_M(0) + n t.
using Equinoctial = Vector6d;

// Elements of an inertial state x = (r [m], v [m/s]) under mu [m^3/s^2]; lambda_M in [0, 2 pi).
// nullopt when the orbit has none: unbound (a <= 0 or e >= 1) or exactly retrograde-equatorial
// (the prograde set is singular at i = 180 deg).
std::optional<Equinoctial> equinoctial_from_cartesian(const Vector6d& x, double mu = kMuEarth);

struct PropagatedState {
  Vector6d x = Vector6d::Zero();    // position [m] and velocity [m/s] at epoch + dt
  Matrix6d jac = Matrix6d::Zero();  // dx(dt) / dE(epoch) [SI per element unit]
};

// Two-body state dt [s] after epoch elements e0, and its Jacobian with respect to e0 (forward-mode
// automatic differentiation through Kepler's equation, so exact to rounding; the n column
// includes the t dn drift of the mean longitude).
PropagatedState propagate_equinoctial(const Equinoctial& e0, double dt, double mu = kMuEarth);

}  // namespace apsis::compute
