#include "compute/pc/monte_carlo_shared.h"

#include <boost/math/special_functions/beta.hpp>
#include <cstdio>
#include <utility>

#include "compute/core/covariance_bounds.h"
#include "compute/pc/foster.h"

namespace apsis::compute::mc_detail {

PcInterval clopper_pearson(int64_t k, int64_t n, double conf) {
  PcInterval iv;
  iv.kind = "95 % Clopper-Pearson";
  if (n <= 0) {
    iv.lo = 0;
    iv.hi = 1;
    return iv;
  }
  const double a = 0.5 * (1.0 - conf);
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  iv.lo = k == 0 ? 0.0 : boost::math::ibeta_inv(kd, nd - kd + 1.0, a);
  iv.hi = k == n ? 1.0 : boost::math::ibeta_inv(kd + 1.0, nd - kd, 1.0 - a);
  return iv;
}

// A binomial estimate as a PcResult.
PcResult binomial_result(std::string method, int64_t hits, int64_t n) {
  PcResult r;
  r.method = std::move(method);
  r.samples = n;
  r.hits = hits;
  r.pc = n > 0 ? static_cast<double>(hits) / static_cast<double>(n) : kNaN;
  r.log10_pc = r.pc > 0 ? std::log10(r.pc) : (r.pc == 0 ? -kInf : kNaN);
  r.interval = clopper_pearson(hits, n);
  r.abs_error = std::max(r.interval->hi - r.pc, r.pc - r.interval->lo);
  return r;
}

std::optional<std::string> beyond_physical_sense(const PcInput& in) {
  for (const Matrix6d* c : {&in.c1, &in.c2}) {
    const double pos = c->topLeftCorner<3, 3>().trace(), vel = c->bottomRightCorner<3, 3>().trace();
    if (!c->allFinite() || !(pos <= 3 * kMaxPositionSigma * kMaxPositionSigma) ||
        !(vel <= 3 * kMaxVelocitySigma * kMaxVelocitySigma)) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "a covariance beyond physical sense (rms sigmas %.3g m, %.3g m/s; at most "
                    "%.3g m and %.3g m/s): no Monte Carlo drawn",
                    std::sqrt(pos / 3), std::sqrt(vel / 3), kMaxPositionSigma, kMaxVelocitySigma);
      return std::string(buf);
    }
  }
  return std::nullopt;
}

PcResult no_states(std::string method) {
  PcResult r;
  r.method = std::move(method);
  r.pc = r.log10_pc = kNaN;
  r.warnings.push_back("Monte Carlo needs both objects' states and 6x6 covariances");
  return r;
}

int64_t default_trials(const PcInput& in, const PcOptions& opt, double lo, double hi) {
  const double p = opt.pc_hint > 0 ? opt.pc_hint : pc_foster(in.plane, in.hbr).pc;
  if (!(p > 0) || !(p < 1)) return *trial_count(p >= 1 ? lo : hi, lo, hi);
  return trial_count(1.96 * 1.96 * (1.0 - p) / (0.01 * p), lo, hi).value_or(hi);
}

Matrix3d encounter_frame(const Vector3d& v_rel) {
  Vector3d z = v_rel.norm() > 0 ? Vector3d(v_rel.normalized()) : Vector3d::UnitZ();
  Vector3d a = std::fabs(z.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d x = a.cross(z).normalized();
  const Vector3d y = z.cross(x);
  Matrix3d f;
  f.row(0) = x.transpose();
  f.row(1) = y.transpose();
  f.row(2) = z.transpose();
  return f;
}

RelativeGaussian relative_gaussian(const PcInput& in) {
  const Matrix3d f = encounter_frame(in.v2 - in.v1);
  Matrix6d rot = Matrix6d::Zero();
  rot.topLeftCorner<3, 3>() = f;
  rot.bottomRightCorner<3, 3>() = f;
  RelativeGaussian g;
  g.mean.head<3>() = f * (in.r2 - in.r1);
  g.mean.tail<3>() = f * (in.v2 - in.v1);
  const Matrix6d c = in.c1 + in.c2;
  g.cov = rot * (0.5 * (c + c.transpose())) * rot.transpose();
  return g;
}

void warn_linear_tilt(const RelativeGaussian& g, std::vector<std::string>& warnings) {
  const double v = g.mean.tail<3>().norm();
  if (!(v > 0)) return;
  const Matrix6d& c = g.cov;
  const double zz = c(2, 2) + g.mean(2) * g.mean(2);
  const double ms = zz * (c(3, 3) + c(4, 4)) + 2.0 * (c(2, 3) * c(2, 3) + c(2, 4) * c(2, 4));
  const double rms = std::sqrt(std::max(ms, 0.0)) / v;
  const Eigen::SelfAdjointEigenSolver<Matrix2d> es(Matrix2d(c.topLeftCorner<2, 2>()),
                                                   Eigen::EigenvaluesOnly);
  const double sigma_min = std::sqrt(std::max(es.eigenvalues()(0), 0.0));
  if (rms > 0.1 * sigma_min) {
    char buf[400];
    if (sigma_min > 0) {
      std::snprintf(buf, sizeof buf,
                    "straight lines leave the orbit here (the velocity covariance moves the miss "
                    "by %.3g m rms, %.2g of the smaller plane sigma %.3g m): mc_twobody is the "
                    "faithful Monte Carlo",
                    rms, rms / sigma_min, sigma_min);
    } else {
      std::snprintf(buf, sizeof buf,
                    "straight lines leave the orbit here (the velocity covariance moves the miss "
                    "by %.3g m rms across a degenerate plane covariance): mc_twobody is the "
                    "faithful Monte Carlo",
                    rms);
    }
    warnings.push_back(buf);
  }
}

}  // namespace apsis::compute::mc_detail
