#include "compute/conjunction/coppola.h"

#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <limits>

namespace apsis::compute {

double coppola_alpha(double gamma) { return boost::math::erfc_inv(gamma); }

CoppolaBounds coppola_bounds_alpha(const Vector3d& r_rel, const Vector3d& v_rel,
                                   const Matrix3d& cov_rel, double hbr, double alpha_c) {
  CoppolaBounds b;
  const double speed = v_rel.norm();
  const double inf = std::numeric_limits<double>::infinity();
  if (!(speed >= 100 * std::numeric_limits<double>::epsilon())) {
    // No relative motion: the linear encounter never ends.
    b.tau0 = b.tau0_gamma1 = -inf;
    b.tau1 = b.tau1_gamma1 = inf;
    b.duration = inf;
    b.midpoint = 0;
    return b;
  }
  // Encounter frame: x along the relative velocity; y, z any orthonormal pair across it (the
  // bounds only use rotation-invariant quantities of the (y, z) plane).
  const Vector3d x = v_rel / speed;
  const Vector3d seed = std::fabs(x.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d y = (seed - x * x.dot(seed)).normalized();
  const Vector3d z = x.cross(y);
  Matrix3d rot;
  rot.row(0) = x.transpose();
  rot.row(1) = y.transpose();
  rot.row(2) = z.transpose();
  const Matrix3d a = rot * cov_rel * rot.transpose();
  const Vector3d r_enc = rot * r_rel;

  // Along-track variance eta^2, its covariance w with the plane, the plane block P: given the
  // in-plane position, the along-track one has mean b'(.) with b = P^-1 w and variance
  // eta^2 - b'w (C12b eqs. 5-6).
  const double eta2 = a(0, 0);
  const Vector2d w = a.block<2, 1>(1, 0);
  const Matrix2d p = a.block<2, 2>(1, 1);
  const Vector2d bvec = p.ldlt().solve(w);
  const double cond_var = std::max(0.0, eta2 - bvec.dot(w));
  const double sv2 = std::sqrt(2.0 * cond_var);  // sqrt(2) sigma_v [m]

  // Entry times into the sphere over the disk |y| <= R: between q0 - R sqrt(1 + b'b) and
  // q0 + R |b| (C12b eqs. 15-16), widened by alpha_c sqrt(2) sigma_v.
  const double q0 = bvec.dot(r_enc.tail<2>());
  const double btb = bvec.squaredNorm();
  const double dmin = -hbr * std::sqrt(btb);
  const double dmax = hbr * std::sqrt(1.0 + btb);
  b.tau0_gamma1 = (q0 - dmax) / speed;
  b.tau1_gamma1 = (q0 - dmin) / speed;
  const double margin = alpha_c * sv2;
  b.tau0 = (q0 - dmax - margin) / speed;
  b.tau1 = (q0 - dmin + margin) / speed;
  // Written as the sum of its two parts (rather than tau1 - tau0) so the duration keeps full
  // relative precision when TCA is far from the midpoint.
  b.duration = (2.0 * margin + (dmax - dmin)) / speed;
  b.midpoint = 0.5 * (b.tau0 + b.tau1);
  return b;
}

CoppolaBounds coppola_bounds(const Vector3d& r_rel, const Vector3d& v_rel, const Matrix3d& cov_rel,
                             double hbr, double gamma) {
  return coppola_bounds_alpha(r_rel, v_rel, cov_rel, hbr, coppola_alpha(gamma));
}

CoppolaBounds coppola_bounds(const Vector3d& r_rel, const Vector3d& v_rel, const Matrix6d& cov_rel,
                             double hbr, double gamma) {
  return coppola_bounds(r_rel, v_rel, Matrix3d(cov_rel.topLeftCorner<3, 3>()), hbr, gamma);
}

}  // namespace apsis::compute
