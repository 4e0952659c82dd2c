// compute/frames/earth_rotation.h: Earth-fixed (ITRF) states to an inertial frame.
#pragma once
#include "compute/core/types.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// Greenwich mean sidereal angle (IAU 1982, with UT1 taken as UTC) [rad], in [0, 2 pi).
double gmst_rad(const Epoch& utc);

// An ITRF state (position [m], velocity [m/s]) turned into a pseudo-inertial frame by the
// Earth's rotation alone: r_i = Rz(-gmst) r, v_i = Rz(-gmst) (v + omega x r). Precession,
// nutation and polar motion are left out: they rotate both objects together, and Pc, miss
// distance and the encounter geometry do not change under a common rotation. The omega x r
// term is what matters (without it the RTN axes are degrees off; see Orekit's ITRF CDM case).
void itrf_to_inertial(const Epoch& utc, const Vector3d& r_itrf, const Vector3d& v_itrf,
                      Vector3d& r_eci, Vector3d& v_eci);

}  // namespace apsis::compute
