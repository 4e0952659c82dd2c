// Tests of compute/uq/trend.h: the spec's oracle (../shared/specs/uq-mav.md 2.9, Y = 3 X1 + X2,
// X3 unused) and closed forms of the requirement solve on Y = a |X1| + noise.
#include "compute/uq/trend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "compute/stats/normal.h"
#include "compute/uq/design.h"

namespace apsis::compute {
namespace {

TEST(Trend, FitLineClosedForm) {
  // y = 2 + 0.5 x exactly: slope, intercept, R^2 = 1; y = x^2 on -1, 0, 1: slope 0, R^2 0.
  const LineFit f = fit_line({0, 1, 2, 3}, {2, 2.5, 3, 3.5});
  EXPECT_NEAR(f.slope, 0.5, 1e-15);
  EXPECT_NEAR(f.intercept, 2.0, 1e-15);
  EXPECT_NEAR(f.r2, 1.0, 1e-15);
  const LineFit v = fit_line({-1, 0, 1}, {1, 0, 1});
  EXPECT_NEAR(v.slope, 0.0, 1e-15);
  EXPECT_NEAR(v.r2, 0.0, 1e-15);
  // R^2 of (0,0), (1,1), (2,3): slope 1.5, SS_res = 1/6, SS_tot = 14/3 -> 1 - 1/28.
  EXPECT_NEAR(fit_line({0, 1, 2}, {0, 1, 3}).r2, 1 - 1.0 / 28, 1e-15);
  EXPECT_THROW(fit_line({1, 1}, {0, 1}), std::invalid_argument);
}

TEST(Trend, EquiprobableBinsHoldNOverK) {
  // With an LHS of N = 1000 and K = 10 each bin holds exactly the points of one decile: its x
  // median is the decile's centre (b + 0.5)/10 to within a stratum (1/N).
  const Eigen::MatrixXd u = latin_hypercube(1000, 1, 3, 0);
  const Eigen::VectorXd y = u.col(0) * 2.0;
  const BinnedPercentiles bp = binned_percentiles(u.col(0), y, 10, {0.0, 1.0});
  ASSERT_EQ(bp.x.size(), 10u);
  for (int b = 0; b < 10; ++b) {
    EXPECT_NEAR(bp.x[b], (b + 0.5) / 10, 1e-3);
    // y = 2 x is monotone: the bin's min and max of y are at its stratum ends.
    EXPECT_NEAR(bp.q[0][b], 2 * b / 10.0, 2e-3);
    EXPECT_NEAR(bp.q[1][b], 2 * (b + 1) / 10.0, 2e-3);
  }
}

TEST(Trend, SpecOracleLinearModel) {
  // Spec 2.9 [computed, LHS N = 10,000, K = 10, bin medians]: Y = 3 X1 + X2, X ~ U(0,1)^3.
  // Tolerances as the spec states: X1 slope 3 +/- 0.05, X2 slope 1 +/- 0.15, X3 |slope| < 0.15;
  // R^2 of X1 ~ 1 (0.99 here), X3 < 0.5 ... and the bootstrap CI covers the true slope.
  const int n = 10000;
  const Eigen::MatrixXd x = latin_hypercube(n, 3, 2026, 7);
  const Eigen::VectorXd y = 3 * x.col(0) + x.col(1);
  const std::vector<InputTrend> t = percentile_trends(x, {"x1", "x2", "x3"}, y);
  ASSERT_EQ(t.size(), 3u);
  const double truth[] = {3.0, 1.0, 0.0};
  const double tol[] = {0.05, 0.15, 0.15};
  for (int j = 0; j < 3; ++j) {
    ASSERT_EQ(t[j].lines.size(), 3u);
    for (const TrendLine& l : t[j].lines) {
      std::printf("%s p=%.5f slope %.4f R2 %.3f sd %.4f CI [%.4f, %.4f] swing %.3f nl %d\n",
                  t[j].name.c_str(), l.level, l.fit.slope, l.fit.r2, l.slope_sd, l.slope_ci_lo,
                  l.slope_ci_hi, l.normalised_swing, l.nonlinear);
      EXPECT_NEAR(l.fit.slope, truth[j], tol[j]) << t[j].name << " p " << l.level;
      EXPECT_FALSE(l.nonlinear) << t[j].name;
      EXPECT_GT(l.slope_sd, 0.0);
      EXPECT_LE(l.slope_ci_lo, l.fit.slope);
      EXPECT_GE(l.slope_ci_hi, l.fit.slope);
    }
    if (j == 0) {
      for (const TrendLine& l : t[j].lines) EXPECT_GT(l.fit.r2, 0.99);
    }
  }
  // Ranking by normalised swing: X1 (swing ~ 3 x 0.9 over a spread of ~3.9), then X2, then X3.
  EXPECT_EQ(t[0].rank, 1);
  EXPECT_EQ(t[1].rank, 2);
  EXPECT_EQ(t[2].rank, 3);
  // The median line on X1: swing = slope (x_10 - x_1) with bin medians 0.05 and 0.95.
  EXPECT_NEAR(t[0].lines[1].swing, 3 * 0.9, 0.05 * 0.9 + 3 * 2e-3);
}

TEST(Trend, VShapeIsFlaggedNonlinear) {
  // Y = |X1 - 0.5| + 0.01 Z: the median line over X1 has slope ~0 and R^2 ~ 0 while the bin
  // medians span ~0.4, far above the bootstrap noise (~0.01/sqrt(N/K)) -> nonlinear. X2: flat.
  const int n = 4000;
  const Eigen::MatrixXd u = latin_hypercube(n, 3, 9, 0);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = std::fabs(u(i, 0) - 0.5) + 0.01 * normal_quantile(u(i, 2));
  TrendOptions o;
  o.levels = {0.5};
  o.replicates = 100;
  const std::vector<InputTrend> t = percentile_trends(u.leftCols(2), {"x1", "x2"}, y, o);
  EXPECT_TRUE(t[0].lines[0].nonlinear) << "R2 " << t[0].lines[0].fit.r2 << " range "
                                       << t[0].lines[0].range << " noise " << t[0].lines[0].noise;
  EXPECT_LT(t[0].lines[0].fit.r2, 0.5);
  EXPECT_FALSE(t[1].lines[0].nonlinear);
}

// The offset s (in sigma) of the upper p_tail point of a U(edge - a w, edge) + sigma Z variable
// above the edge, for a w >> sigma: P(> edge + s sigma) = sigma/(a w) int_s^inf Q(z) dz
// = sigma/(a w) (phi(s) - s Q(s)) = p_tail; Newton on the convex left side.
double tail_offset(double p_tail, double aw, double sigma) {
  const double target = p_tail * aw / sigma;
  double s = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double phi = std::exp(-0.5 * s * s) / std::sqrt(2 * M_PI), q = normal_cdf(-s);
    s -= (phi - s * q - target) / (-q);
  }
  return s;
}

// Y = a |X1| + sigma Z with X1 ~ U(-1, 1) deg, a = 100 km/deg, sigma = 0.1 km.
struct VCase {
  Eigen::VectorXd x, y;
};
VCase v_case(int n, double a, double sigma) {
  const Eigen::MatrixXd u = latin_hypercube(n, 2, 55, 0);
  VCase c{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    c.x(i) = -1 + 2 * u(i, 0);
    c.y(i) = a * std::fabs(c.x(i)) + sigma * normal_quantile(u(i, 1));
  }
  return c;
}

TEST(Trend, RequirementSolveClosedForm) {
  // Requirement Y <= R = 25 km. In a bin of t = |x| of width w = 1/K (|X1| ~ U(0, 1)), the
  // 99.865 % point of a t + sigma Z sits at the bin's far edge plus s sigma, where s solves
  // phi(s) - s Q(s) = 0.00135 a w / sigma (the uniform-plus-normal tail; s = 1.10 here), so the
  // fitted high-tail line is a t + a w/2 + s sigma and d_max = R/a - w/2 - s sigma/a
  // = 0.25 - 0.025 - 0.0011 = 0.2239 deg. Sampling noise of the 20 bin percentiles (500 points
  // each, density 0.027/km at the point) moves the line by ~0.03 km: 3e-4 deg; the tolerance
  // 2e-3 deg also covers s to +/- 0.1. The coarse bound the method guarantees is
  // |d_max - R/a| <= w/2 + 3 sigma/a.
  const double a = 100, sigma = 0.1, R = 25;
  const VCase c = v_case(10000, a, sigma);
  RequirementOptions o;
  o.centre = 0.0;
  const RequirementSolve s = solve_requirement(c.x, c.y, -INFINITY, R, o);
  const double w = 1.0 / o.bins;
  const double s_tail = tail_offset(0.00135, a * w, sigma);
  const double expected = R / a - w / 2 - s_tail * sigma / a;
  std::printf(
      "requirement: s = %.4f, expected d_max %.5f, got abs %.5f (R2 %.4f) signed %.5f (R2 %.4f)\n",
      s_tail, expected, s.abs_fit.d_max, s.abs_fit.high.r2, s.signed_fit.d_max,
      s.signed_fit.high.r2);
  EXPECT_TRUE(s.used_abs);
  EXPECT_EQ(s.chosen().status, RequirementStatus::Bounded);
  EXPECT_NEAR(s.chosen().d_max, expected, 2e-3);
  EXPECT_LE(std::fabs(s.chosen().d_max - R / a), w / 2 + 3 * sigma / a);
  EXPECT_NEAR(s.chosen().high.slope, a, 0.01 * a);
  EXPECT_NEAR(s.chosen().x_lo, -s.chosen().d_max, 1e-15);
  EXPECT_NEAR(s.chosen().x_hi, s.chosen().d_max, 1e-15);
  EXPECT_FALSE(s.chosen().extrapolated);
  // The V shape defeats the signed model (its high-tail R^2 is near 0).
  EXPECT_LT(s.signed_fit.score, 0.2);
  // JSON: the open side is null (JSON has no infinity), the chosen model named.
  const nlohmann::json j = to_json(s);
  EXPECT_TRUE(j["lo"].is_null());
  EXPECT_EQ(j["hi"].get<double>(), R);
  EXPECT_EQ(j["model"], "abs");
  EXPECT_EQ(j["abs"]["d_max"].get<double>(), s.abs_fit.d_max);
  EXPECT_EQ(j["abs"]["status"], "bounded");

  // A symmetric band [-25, 25] km: the low tail (~ a t - a w/2 - s sigma) never leaves it.
  EXPECT_NEAR(solve_requirement(c.x, c.y, -R, R, o).chosen().d_max, s.chosen().d_max, 1e-12);
  // Default centre = the sample median of x (within ~1/sqrt(N) = 0.01 deg of 0 for U(-1, 1)):
  // each t-bin then mixes a |t +/- c|, adding up to |c| to the tail; 3 sd = 0.03 deg.
  EXPECT_NEAR(solve_requirement(c.x, c.y, -INFINITY, R).chosen().d_max, expected, 0.03);
}

TEST(Trend, RequirementStatuses) {
  const double a = 100, sigma = 0.1;
  const VCase c = v_case(4000, a, sigma);
  RequirementOptions o;
  o.centre = 0.0;
  // Never met: the nominal's own upper tail (a w/2 + s sigma ~ 2.6 km) is above 1 km.
  const RequirementSolve never = solve_requirement(c.x, c.y, -INFINITY, 1.0, o);
  EXPECT_EQ(never.chosen().status, RequirementStatus::NotMetAtNominal);
  EXPECT_EQ(never.chosen().d_max, 0.0);
  // Met over the sampled range (|x| <= 1 deg keeps Y <= 100 + 2.6 < 1000 km): d_max is the edge,
  // unless extrapolation is allowed: then the line's own bound (1000 - 2.6)/100 ~ 9.97 deg.
  const RequirementSolve all = solve_requirement(c.x, c.y, -INFINITY, 1000.0, o);
  EXPECT_EQ(all.chosen().status, RequirementStatus::MetOverSampledRange);
  EXPECT_NEAR(all.chosen().d_max, c.x.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_FALSE(all.chosen().extrapolated);
  o.allow_extrapolation = true;
  const RequirementSolve ext = solve_requirement(c.x, c.y, -INFINITY, 1000.0, o);
  EXPECT_TRUE(ext.chosen().extrapolated);
  EXPECT_NEAR(ext.chosen().d_max, (1000 - 2.6) / a, 0.01);
  EXPECT_THROW(solve_requirement(c.x, c.y, -INFINITY, INFINITY), std::invalid_argument);
  EXPECT_THROW(solve_requirement(c.x, c.y, 2, 1), std::invalid_argument);
}

TEST(Trend, RequirementSignedModel) {
  // Y = 100 X1 + 0.1 Z, X1 ~ U(-1, 1), band (-inf, 25]: the signed model's high tail is
  // 100 x + a w/2 + s sigma as above (x-bins of width w = 2/K = 0.1 deg, K = 20), so
  // x_hi = 0.25 - 0.05 - s sigma/a and x_lo is the sampled minimum (no lower constraint).
  const int n = 10000;
  const Eigen::MatrixXd u = latin_hypercube(n, 2, 56, 0);
  Eigen::VectorXd x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x(i) = -1 + 2 * u(i, 0);
    y(i) = 100 * x(i) + 0.1 * normal_quantile(u(i, 1));
  }
  RequirementOptions o;
  o.centre = 0.0;
  const RequirementSolve s = solve_requirement(x, y, -INFINITY, 25.0, o);
  const RequirementFit& f = s.signed_fit;
  EXPECT_EQ(f.status, RequirementStatus::Bounded);
  const double s_tail = tail_offset(0.00135, 100 * 0.1, 0.1);  // a w = 10 km: s = 0.73
  EXPECT_NEAR(f.x_hi, 0.25 - 0.05 - s_tail * 0.1 / 100, 2e-3);
  EXPECT_EQ(f.x_lo, x.minCoeff());
  EXPECT_NEAR(f.d_max, f.x_hi, 1e-15);
  EXPECT_GT(f.score, 0.99);
}

TEST(Trend, SignedSideWithoutCrossingIsNoBound) {
  // Y = 100 X1 + 0.1 Z, X1 ~ U(-0.1, 1), centre 0, band (-inf, 25]: the high tail crosses 25
  // near x = 0.2 (as above); below the centre nothing crosses, and the sample ends at -0.1.
  // That edge is where the runs stop, not a bound: d_max comes from the crossing (0.2), not
  // min(0.1, 0.2) = 0.1, and crossed_lo says the lower side has none.
  const int n = 10000;
  const Eigen::MatrixXd u = latin_hypercube(n, 2, 57, 0);
  Eigen::VectorXd x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x(i) = -0.1 + 1.1 * u(i, 0);
    y(i) = 100 * x(i) + 0.1 * normal_quantile(u(i, 1));
  }
  RequirementOptions o;
  o.centre = 0.0;
  const RequirementSolve s = solve_requirement(x, y, -INFINITY, 25.0, o);
  const RequirementFit& f = s.signed_fit;
  EXPECT_EQ(f.status, RequirementStatus::Bounded);
  EXPECT_FALSE(f.crossed_lo);
  EXPECT_TRUE(f.crossed_hi);
  EXPECT_EQ(f.x_lo, x.minCoeff());  // the sampled edge, reported as such
  EXPECT_NEAR(f.d_max, f.x_hi, 1e-15);
  EXPECT_GT(f.d_max, 0.15);
  // The abs model on the same band crosses too; on a band nothing reaches it does not.
  EXPECT_TRUE(s.abs_fit.crossed_hi || s.abs_fit.status != RequirementStatus::Bounded);
  const RequirementSolve none = solve_requirement(x, y, -INFINITY, 1000.0, o);
  EXPECT_EQ(none.signed_fit.status, RequirementStatus::MetOverSampledRange);
  EXPECT_FALSE(none.signed_fit.crossed_lo || none.signed_fit.crossed_hi);
  EXPECT_FALSE(none.abs_fit.crossed_hi);
}

}  // namespace
}  // namespace apsis::compute
