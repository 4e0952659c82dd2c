#include "compute/frames/rtn.h"

namespace apsis::compute {

Matrix3d rtn_to_inertial(const Vector3d& r, const Vector3d& v) {
  const Vector3d R = r.normalized();
  const Vector3d N = r.cross(v).normalized();
  const Vector3d T = N.cross(R);
  Matrix3d m;
  m.col(0) = R;
  m.col(1) = T;
  m.col(2) = N;
  return m;
}

namespace {
Matrix6d block_rotation(const Matrix3d& m) {
  Matrix6d b = Matrix6d::Zero();
  b.topLeftCorner<3, 3>() = m;
  b.bottomRightCorner<3, 3>() = m;
  return b;
}
}  // namespace

Matrix6d covariance_rtn_to_inertial(const Matrix6d& cov_rtn, const Vector3d& r, const Vector3d& v) {
  const Matrix6d b = block_rotation(rtn_to_inertial(r, v));
  const Matrix6d c = b * cov_rtn * b.transpose();
  return 0.5 * (c + c.transpose());
}

Matrix6d covariance_inertial_to_rtn(const Matrix6d& cov_eci, const Vector3d& r, const Vector3d& v) {
  const Matrix6d b = block_rotation(rtn_to_inertial(r, v));
  const Matrix6d c = b.transpose() * cov_eci * b;
  return 0.5 * (c + c.transpose());
}

}  // namespace apsis::compute
