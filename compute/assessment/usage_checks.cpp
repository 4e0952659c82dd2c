#include "compute/assessment/usage_checks.h"

#include <Eigen/Eigenvalues>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <cstdio>

#include "compute/conjunction/covariance_repair.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {

namespace {
bool npd(const Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(0.5 * (m + m.transpose()));
  return es.eigenvalues()(0) <= 0;
}
std::string fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

UsageChecks check_usage(const PcInput& in, double pc2d, double nc3d) {
  // NaN nc3d = computed but failed; negative = not computed.
  UsageChecks u;
  const Vector3d r = in.r2 - in.r1, v = in.v2 - in.v1;
  const Matrix3d a_raw = (in.c1 + in.c2).topLeftCorner<3, 3>();
  // The relative position covariance with CARA's eigenvalue clipping, inverted.
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(0.5 * (a_raw + a_raw.transpose()));
  const double clip = std::pow(kClipFactor * in.hbr, 2);
  const Vector3d lam = es.eigenvalues().cwiseMax(clip);
  const Matrix3d a_inv =
      es.eigenvectors() * lam.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  const double rar = r.dot(a_inv * r), rav = r.dot(a_inv * v), vav = v.dot(a_inv * v);
  u.t_min_s = vav > 0 ? -rav / vav : 0;
  u.sigma_t_s = vav > 0 ? 1.0 / std::sqrt(vav) : INFINITY;
  const double dtau = u.sigma_t_s * std::sqrt(2.0) * boost::math::erfc_inv(1e-16);
  u.t_begin_s = u.t_min_s - dtau;
  u.t_end_s = u.t_min_s + dtau;
  u.period_min_s = std::min(orbital_period({in.r1, in.v1}), orbital_period({in.r2, in.v2}));
  (void)rar;

  const double extended = std::min(1.0, 2 * dtau / u.period_min_s);
  const double offset =
      std::min(1.0, std::max(std::fabs(u.t_begin_s), std::fabs(u.t_end_s)) / u.period_min_s);
  const bool npd1 = npd(in.c1.topLeftCorner<3, 3>()), npd2 = npd(in.c2.topLeftCorner<3, 3>());
  const bool npd_rel = es.eigenvalues()(0) <= 0;
  const double speed = v.norm();
  const double cosang = r.norm() > 0 && speed > 0 ? std::fabs(r.dot(v)) / (r.norm() * speed) : 0;

  u.flags.push_back(
      {"extended", extended, 0.02, extended > 0.02,
       fmt("encounter lasts %.3g s, %.2g of the shorter orbital period", 2 * dtau, extended)});
  u.flags.push_back({"offset", offset, 0.01, offset > 0.01,
                     fmt("conjunction bounds reach %.3g s from TCA (%.2g of the period)",
                         std::max(std::fabs(u.t_begin_s), std::fabs(u.t_end_s)), offset)});
  u.flags.push_back({"low_relative_velocity", speed, 100.0, speed < 100.0,
                     fmt("relative speed %.4g m/s", speed)});
  const int npd_count = npd1 + npd2 + npd_rel;
  std::string which;
  if (npd1) which += "primary ";
  if (npd2) which += "secondary ";
  if (npd_rel) which += "relative ";
  u.flags.push_back({"covariance_remediated", static_cast<double>(npd_count), 0.5, npd_count > 0,
                     npd_count ? "not positive definite: " + which + "position covariance"
                               : "position covariances positive definite"});
  u.flags.push_back({"not_perpendicular", cosang, 0.01, cosang > 0.01,
                     fmt("miss vector %.3g deg from perpendicular to the relative velocity",
                         std::asin(std::min(1.0, cosang)) * 180 / 3.14159265358979323846)});
  if (nc3d >= 0 && std::isfinite(nc3d)) {
    const double m = std::max(nc3d, pc2d);
    const double inacc = m > 0 ? std::fabs(nc3d - pc2d) / m : 0;
    u.flags.push_back({"inaccurate", inacc, 0.02, inacc > 0.02,
                       fmt("3-D Nc and 2-D Pc differ by %.3g of the larger", inacc)});
  }

  bool invalid = false;
  for (const auto& f : u.flags) {
    if (f.raised && f.name != "covariance_remediated" && f.name != "not_perpendicular")
      invalid = true;
  }
  u.pc2d_valid = !invalid;
  if (u.pc2d_valid) {
    u.recommended_method = "foster";
    u.reason = "short, fast encounter: the 2-D Pc's assumptions hold";
  } else if (nc3d >= 0 && !std::isfinite(nc3d)) {
    u.recommended_method = "mc_twobody";
    u.reason = "the 2-D assumptions fail and the 3-D Nc did not converge: two-body Monte Carlo";
  } else {
    u.recommended_method = "hall3d";
    u.reason = "the 2-D assumptions fail (see flags): the 3-D Nc with curvilinear motion applies";
  }
  return u;
}

}  // namespace apsis::compute
