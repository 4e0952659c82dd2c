// compute/frames/rtn.h: the object-centred RTN frame (CCSDS 508.0-B-1 annex E) and its use on
// covariances.
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// Columns R, T, N of an inertial state's RTN frame: R = r/|r|, N = (r x v)/|r x v|, T = N x R.
// Multiplying by it takes RTN components to inertial ones. Position [m], velocity [m/s].
Matrix3d rtn_to_inertial(const Vector3d& r_eci, const Vector3d& v_eci);

// A 6x6 position-velocity covariance from RTN to inertial, as CARA's RIC2ECI does it:
// the block-diagonal rotation diag(M, M), with no omega x r term for the rotating frame, then
// symmetrised. Units stay [m^2, m^2/s, m^2/s^2].
Matrix6d covariance_rtn_to_inertial(const Matrix6d& cov_rtn, const Vector3d& r_eci,
                                    const Vector3d& v_eci);
// The inverse rotation of covariance_rtn_to_inertial.
Matrix6d covariance_inertial_to_rtn(const Matrix6d& cov_eci, const Vector3d& r_eci,
                                    const Vector3d& v_eci);

}  // namespace apsis::compute
