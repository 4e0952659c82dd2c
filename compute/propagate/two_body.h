// compute/propagate/two_body.h: Keplerian (two-body) propagation of a Cartesian state.
#pragma once
#include "compute/core/constants.h"
#include "compute/core/types.h"

namespace apsis::compute {

struct CartesianState {
  Vector3d r = Vector3d::Zero();  // position [m]
  Vector3d v = Vector3d::Zero();  // velocity [m/s]
};

// State after dt [s] (negative goes back) under a point-mass field mu [m^3/s^2]: universal
// variables with Lagrange f and g (Vallado, Fundamentals of Astrodynamics, algorithm 8), valid
// for elliptic, parabolic and hyperbolic orbits.
CartesianState propagate_two_body(const CartesianState& s0, double dt, double mu = kMuEarth);

// Orbital period [s] of an elliptic state; +infinity for an unbound one.
double orbital_period(const CartesianState& s, double mu = kMuEarth);

}  // namespace apsis::compute
