// compute/pc/hall3d_elements.h: the equinoctial elements 3-D Nc works in (Hall 2021): mean motion,
// eccentricity and inclination vectors, mean longitude (Vallado & Alfano 2015, AAS 15-537,
// prograde set), with two-body motion and its exact Jacobian.
#pragma once
#include <optional>

#include "compute/core/constants.h"
#include "compute/core/types.h"
#include "compute/propagate/equinoctial.h"

namespace apsis::compute {

// The elements themselves and their conversions are compute/propagate/equinoctial.h (the
// prograde set, fr = +1, is the one used here; retrograde orbits are handled by reorienting
// the axes, as CARA does).

struct PropagatedState {
  Vector6d x = Vector6d::Zero();    // position [m] and velocity [m/s] at epoch + dt
  Matrix6d jac = Matrix6d::Zero();  // dx(dt) / dE(epoch) [SI per element unit]
};

// Two-body state dt [s] after epoch elements e0, and its Jacobian with respect to e0 (forward-mode
// automatic differentiation through Kepler's equation, so exact to rounding; the n column
// includes the t dn drift of the mean longitude).
PropagatedState propagate_equinoctial(const Equinoctial& e0, double dt, double mu = kMuEarth);

}  // namespace apsis::compute
