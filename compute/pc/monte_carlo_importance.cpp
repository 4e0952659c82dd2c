// The "mc_importance" method of compute/pc/monte_carlo.h: importance sampling of the linear-
// motion Pc with a defensive mixture on the hard-body disk.
#include <algorithm>
#include <cmath>
#include <vector>

#include "compute/core/constants.h"
#include "compute/pc/monte_carlo.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_methods.h"
#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

using namespace mc_detail;

constexpr double kLn10 = 2.30258509299404568402;

constexpr int64_t kImportanceBlock = 4096;
constexpr int64_t kNoPilotTrials = 1000000;  // when the pilot cannot size the run
constexpr double kShareUniform = 0.45, kShareShifted = 0.45, kShareDefensive = 0.10;

// A 2-D normal: mean, factor and the pieces of its log density.
struct Normal2 {
  Vector2d mean;
  Matrix2d factor;      // L, L L^T = cov
  Matrix2d inverse;     // cov^-1
  double log_norm = 0;  // -log(2 pi sqrt(det cov))
  double log_density(const Vector2d& x) const {
    const Vector2d d = x - mean;
    return log_norm - 0.5 * d.dot(inverse * d);
  }
};

Normal2 make_normal2(const Vector2d& mean, const Matrix2d& cov) {
  Normal2 n;
  n.mean = mean;
  Eigen::LLT<Matrix2d> llt(cov);
  n.factor = llt.matrixL();
  n.inverse = cov.inverse();
  n.log_norm = -std::log(2.0 * kPi) - std::log(n.factor(0, 0) * n.factor(1, 1));
  return n;
}

struct ImportanceSetup {
  Normal2 plane;    // p: the true marginal of xi (plane coordinates of the relative position)
  Normal2 shifted;  // G
  double radius_u = 0, log_u = 0;         // U: disk radius [m], log of its density
  Eigen::Matrix<double, 4, 1> cond_mean;  // mean of (z, vx, vy, vz) at xi = plane mean
  Eigen::Matrix<double, 4, 2> gain;       // d(cond mean)/d xi
  Eigen::Matrix<double, 4, 4> cond_factor;
  double hbr2 = 0;
  double log_w_ref = 0;  // log of the weight at the closest point: the scale of the sums
};

// The point of the disk |x| <= radius closest to mean in the metric of cov [m].
Vector2d closest_point_on_disk(const Vector2d& mean, const Matrix2d& cov, double radius) {
  if (mean.norm() <= radius) return mean;
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(cov);
  const Vector2d c = es.eigenvalues();
  const Vector2d mu = es.eigenvectors().transpose() * mean;
  // x_i = mu_i / (1 + lambda c_i), |x| = radius: g(lambda) decreases from |mean| to 0.
  const auto g = [&](double lam) {
    return std::hypot(mu(0) / (1 + lam * c(0)), mu(1) / (1 + lam * c(1))) - radius;
  };
  double lo = 0, hi = 1.0 / c.minCoeff();
  while (g(hi) > 0) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  const double lam = hi;
  const Vector2d x(mu(0) / (1 + lam * c(0)), mu(1) / (1 + lam * c(1)));
  return es.eigenvectors() * x;
}

ImportanceSetup importance_setup(const PcInput& in, std::vector<std::string>& warnings) {
  const RelativeGaussian rg = relative_gaussian(in);
  bool clipped = false;
  // Clip the joint covariance first, so that the conditionals below come from one valid normal.
  const Matrix6d l6 = psd_factor<6>(rg.cov, &clipped);
  if (clipped) warnings.push_back(kClipWarning);
  Matrix6d c = l6 * l6.transpose();
  Matrix2d cxi = c.topLeftCorner<2, 2>();
  {
    // A degenerate plane covariance: CARA's clipping to (1e-4 HBR)^2 (as pc_foster does).
    Eigen::SelfAdjointEigenSolver<Matrix2d> es(cxi);
    const double floor = std::pow(1e-4 * std::max(in.hbr, 1e-3), 2);
    if (es.eigenvalues().minCoeff() < floor) {
      Vector2d ev = es.eigenvalues().cwiseMax(floor);
      cxi = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
      c.topLeftCorner<2, 2>() = cxi;
      warnings.push_back(
          "encounter-plane covariance not positive definite: eigenvalues clipped "
          "to (1e-4 HBR)^2 as CARA does");
    }
  }
  ImportanceSetup s;
  s.hbr2 = in.hbr * in.hbr;
  const Vector2d mxi = rg.mean.head<2>();
  s.plane = make_normal2(mxi, cxi);
  const Eigen::Matrix<double, 4, 2> crx = c.bottomLeftCorner<4, 2>();
  s.gain = crx * cxi.inverse();
  s.cond_mean = rg.mean.tail<4>();
  const Eigen::Matrix<double, 4, 4> cond = c.bottomRightCorner<4, 4>() - s.gain * crx.transpose();
  s.cond_factor = psd_factor<4>(cond, nullptr);

  // U: the disk, widened by the spread of a trial's own miss about xi: its along-track position
  // z times the tilt (vx, vy) / |v| of its velocity (at most one HBR more).
  const double vnom = std::max(rg.mean.tail<3>().norm(), 1e-9);
  const double zz = c(2, 2) + rg.mean(2) * rg.mean(2);
  const double tilt = c(3, 3) + c(4, 4) + rg.mean(3) * rg.mean(3) + rg.mean(4) * rg.mean(4);
  const double spread = std::sqrt(zz * tilt) / vnom;
  s.radius_u = in.hbr + std::min(4.0 * spread, in.hbr);
  s.log_u = -std::log(kPi * s.radius_u * s.radius_u);

  // G: centred on the closest point of the disk, principal variances clipped to (HBR/2)^2.
  const Vector2d centre = closest_point_on_disk(mxi, cxi, in.hbr);
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(cxi);
  const Vector2d ev = es.eigenvalues().cwiseMin(0.25 * s.hbr2);
  s.shifted =
      make_normal2(centre, es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose());

  // Reference weight: at the closest point.
  const double lp = s.plane.log_density(centre);
  const double lu = centre.norm() <= s.radius_u ? s.log_u : -kInf;
  const double lg = s.shifted.log_density(centre);
  const double mx = std::max({lu, lg, lp});
  s.log_w_ref =
      lp - (mx + std::log(kShareUniform * std::exp(lu - mx) + kShareShifted * std::exp(lg - mx) +
                          kShareDefensive * std::exp(lp - mx)));
  return s;
}

struct WeightSums {
  double sum = 0, sum2 = 0;  // of w hit / w_ref and its square
  int64_t hits = 0;
};

WeightSums importance_block(const ImportanceSetup& s, Xoshiro256pp& g, const ZigguratTables& t,
                            int64_t n) {
  WeightSums out;
  for (int64_t i = 0; i < n; ++i) {
    const double pick = g.uniform_open();
    Vector2d xi;
    double a, b;
    if (pick < kShareUniform) {
      const double rad = s.radius_u * std::sqrt(g.uniform_open());
      const double ang = 2.0 * kPi * g.uniform_open();
      xi = Vector2d(rad * std::cos(ang), rad * std::sin(ang));
    } else {
      standard_normal_pair(g, t, a, b);
      const Normal2& src = pick < kShareUniform + kShareShifted ? s.shifted : s.plane;
      xi = src.mean + src.factor * Vector2d(a, b);
    }
    double z[4];
    standard_normal_pair(g, t, z[0], z[1]);
    standard_normal_pair(g, t, z[2], z[3]);
    const Eigen::Matrix<double, 4, 1> rest = s.cond_mean + s.gain * (xi - s.plane.mean) +
                                             s.cond_factor * Eigen::Map<const Eigen::Vector4d>(z);
    const Vector3d r(xi(0), xi(1), rest(0));
    const Vector3d v(rest(1), rest(2), rest(3));
    if (r.cross(v).squaredNorm() >= s.hbr2 * v.squaredNorm()) continue;  // a miss scores 0
    // The likelihood ratio p / q, in logs: the densities may be far below the double range.
    const double lp = s.plane.log_density(xi);
    const double lu = xi.squaredNorm() <= s.radius_u * s.radius_u ? s.log_u : -kInf;
    const double lg = s.shifted.log_density(xi);
    const double mx = std::max({lu, lg, lp});
    const double lq =
        mx + std::log(kShareUniform * std::exp(lu - mx) + kShareShifted * std::exp(lg - mx) +
                      kShareDefensive * std::exp(lp - mx));
    const double w = std::exp(lp - lq - s.log_w_ref);
    out.sum += w;
    out.sum2 += w * w;
    ++out.hits;
  }
  return out;
}

// Runs n importance trials of stream tag and returns the sums over them, reduced in block order.
WeightSums importance_run(const ImportanceSetup& s, int64_t n, uint64_t seed, uint64_t tag,
                          int threads) {
  const ZigguratTables& tables = ziggurat_tables();
  const int64_t n_blocks = block_count(n, kImportanceBlock);
  std::vector<WeightSums> parts(n_blocks);
  for_each_block(n_blocks, threads, [&](int64_t b) {
    Xoshiro256pp g(seed, stream_id(tag, b));
    const int64_t count = std::min(kImportanceBlock, n - b * kImportanceBlock);
    parts[b] = importance_block(s, g, tables, count);
  });
  WeightSums total;
  for (const WeightSums& p : parts) {
    total.sum += p.sum;
    total.sum2 += p.sum2;
    total.hits += p.hits;
  }
  return total;
}

}  // namespace

PcResult pc_mc_importance(const PcInput& in, const PcOptions& opt) {
  if (!in.has_states) return no_states("mc_importance");
  PcResult r;
  r.method = "mc_importance";
  if (!(in.hbr > 0)) {
    r.pc = 0;
    r.log10_pc = -kInf;
    r.interval = PcInterval{0, 0, "95 % normal (importance-sampling weights)"};
    return r;
  }
  const ImportanceSetup s = importance_setup(in, r.warnings);
  warn_linear_tilt(relative_gaussian(in), r.warnings);
  int64_t n = opt.samples;
  if (n <= 0) {
    constexpr int64_t kPilot = 1 << 14;
    const WeightSums p = importance_run(s, kPilot, opt.seed, kTagPilot, opt.threads);
    if (p.sum > 0) {
      const double mean = p.sum / kPilot;
      const double var = std::max(p.sum2 / kPilot - mean * mean, 0.0) * kPilot / (kPilot - 1);
      const double need = 1.96 * 1.96 * var / (mean * mean) / (0.08 * 0.08);
      if (const auto count = trial_count(need, double(kPilot), 1e8)) {
        n = *count;
      } else {
        // The pilot's weights left the double range (a covariance far from positive definite
        // makes the plane nearly degenerate: weights of 1e-288 whose squares are 0, and 0 / 0).
        n = kNoPilotTrials;
        r.warnings.push_back(
            "importance sampling: the pilot's weights under- or overflowed (a covariance far from "
            "positive definite?); 1e6 trials drawn, the interval may not be reliable");
      }
    } else {
      n = kNoPilotTrials;  // no hit in the pilot: Pc far below the proposal's reach, say so
    }
  }
  const WeightSums t = importance_run(s, n, opt.seed, kTagImportance, opt.threads);
  const double nd = static_cast<double>(n);
  const double mean = t.sum / nd;
  const double var = n > 1 ? std::max(t.sum2 / nd - mean * mean, 0.0) * nd / (nd - 1) : 0.0;
  const double se = std::sqrt(var / nd);
  const double scale = std::exp(s.log_w_ref);
  r.samples = n;
  r.hits = t.hits;
  r.pc = mean * scale;
  r.log10_pc = mean > 0 ? (std::log(mean) + s.log_w_ref) / kLn10 : -kInf;
  r.interval = PcInterval{std::max(0.0, (mean - 1.96 * se) * scale), (mean + 1.96 * se) * scale,
                          "95 % normal (importance-sampling weights)"};
  r.abs_error = 1.96 * se * scale;
  return r;
}

std::unique_ptr<PcMethod> make_mc_importance_method() {
  return std::make_unique<MonteCarloMethod>(
      "mc_importance",
      "Monte Carlo, linear motion, importance sampling: defensive mixture on the hard-body "
      "disk, likelihood-ratio weights (unbiased; 95 % normal interval)",
      pc_mc_importance);
}

}  // namespace apsis::compute
