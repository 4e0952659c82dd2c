// compute/propagate/clohessy_wiltshire.h: the Clohessy-Wiltshire (Hill) closed form of relative
// motion about a circular orbit (spec 5.2), in the RTN frame of the reference.
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// The 6x6 state transition matrix of the CW equations over tau [s] for mean motion n [rad/s]:
// state (x radial, y along-track, z cross-track [m], then their rates [m/s]) in the rotating
// RTN frame of the reference orbit. Exact for any tau of either sign.
Matrix6d cw_stm(double n, double tau);

// Displacement [m] in RTN at tau [s] of an impulsive dv_rtn [m/s] applied at time 0 with zero
// initial offset: the position-velocity block of cw_stm times dv (spec 5.2's x, y, z).
Vector3d cw_displacement(double n, double tau, const Vector3d& dv_rtn);

}  // namespace apsis::compute
