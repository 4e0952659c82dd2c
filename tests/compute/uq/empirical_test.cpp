// Tests of compute/uq/empirical.h against the spec's oracles (../shared/specs/uq-mav.md 2.4),
// NumPy (tests/fixtures/uq_oracle.json, made by tests/fixtures/make_uq_oracle.py) and the exact
// bootstrap variance of the empirical CDF.
#include "compute/uq/empirical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "compute/stats/normal.h"
#include "compute/uq/design.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const nlohmann::json& oracle() {
  static const nlohmann::json j =
      test::load_json(test::source_dir() / "tests/fixtures/uq_oracle.json");
  return j;
}

Eigen::VectorXd vec(const nlohmann::json& a) {
  Eigen::VectorXd v(a.size());
  for (size_t i = 0; i < a.size(); ++i) v(static_cast<Eigen::Index>(i)) = a[i];
  return v;
}

// N standard normals through the quantile of a plain MC design (seeded).
Eigen::VectorXd normal_sample(int n, uint64_t seed) {
  const Eigen::MatrixXd u = monte_carlo_design(n, 1, seed, 0);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = normal_quantile(u(i, 0));
  return y;
}

TEST(Empirical, Type7SpecOracle) {
  // Spec 2.4 [computed]: data 1..10.
  Eigen::VectorXd y(10);
  for (int i = 0; i < 10; ++i) y(i) = 10 - i;  // unsorted on purpose
  const std::vector<double> q = percentiles_type7(y, {0.25, 0.5, 0.9, 0.99, 0.0, 1.0});
  EXPECT_NEAR(q[0], 3.25, 1e-14);
  EXPECT_NEAR(q[1], 5.5, 1e-14);
  EXPECT_NEAR(q[2], 9.1, 1e-14);
  EXPECT_NEAR(q[3], 9.91, 1e-14);
  EXPECT_EQ(q[4], 1.0);
  EXPECT_EQ(q[5], 10.0);
  const std::vector<double> s = sorted_copy(y);
  EXPECT_EQ(ecdf_sorted(s, 0.5), 0.0);
  EXPECT_EQ(ecdf_sorted(s, 3.0), 0.3);  // F_n counts y_i <= t
  EXPECT_EQ(ecdf_sorted(s, 3.5), 0.3);
  EXPECT_EQ(ecdf_sorted(s, 10.0), 1.0);
  EXPECT_THROW(quantile_type7_sorted({}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7_sorted(s, 1.5), std::invalid_argument);
  Eigen::VectorXd bad = y;
  bad(3) = NAN;
  EXPECT_THROW(summarize(bad), std::invalid_argument);
}

TEST(Empirical, MatchesNumpyPercentiles) {
  // numpy.percentile(method="linear") computes the same interpolation in a different order:
  // agreement to a few ulps of the data's scale (1e-13 relative to max(1, |q|)).
  for (const auto& c : oracle()["percentiles"]) {
    const Eigen::VectorXd x = vec(c["x"]);
    const std::vector<double> p = c["p"];
    const EmpiricalSummary s = summarize(x, p);
    for (size_t k = 0; k < p.size(); ++k) {
      const double want = c["q"][k];
      EXPECT_NEAR(s.q[k], want, 1e-13 * std::max(1.0, std::fabs(want)))
          << "n " << x.size() << " p " << p[k];
    }
    EXPECT_NEAR(s.mean, c["mean"].get<double>(), 1e-13 * std::max(1.0, std::fabs(s.mean)));
    EXPECT_NEAR(s.sd, c["sd"].get<double>(), 1e-12 * std::max(1.0, s.sd));
    EXPECT_EQ(s.min, x.minCoeff());
    EXPECT_EQ(s.max, x.maxCoeff());
  }
  const std::vector<double> levels = paper_percentile_levels();
  ASSERT_EQ(levels.size(), 7u);
  // 0.135 % and 99.865 % are Phi(-3) and Phi(3) rounded to the paper's digits.
  EXPECT_NEAR(levels.front(), normal_cdf(-3.0), 5e-6);
  EXPECT_NEAR(levels.back(), normal_cdf(3.0), 5e-6);
}

TEST(Empirical, BootstrapSdMatchesExactVariance) {
  // Spec 2.4: the exact bootstrap variance of F*(t) is F_n(t)(1 - F_n(t))/n; at the median of
  // n = 10,000 points sd = 0.005 and the 3-sigma half-width is 0.015. The Monte Carlo sd from
  // R = 1000 replicates has a relative sd of about 1/sqrt(2 (R - 1)) = 2.2 % (F* is binomial,
  // nearly normal here), so the spec's 10 % is a 4.5 sigma bound at each of the 5 points.
  const int n = 10000;
  const Eigen::VectorXd y = normal_sample(n, 77);
  const std::vector<double> s = sorted_copy(y);
  const std::vector<double> grid = {quantile_type7_sorted(s, 0.1), quantile_type7_sorted(s, 0.3),
                                    s[n / 2 - 1], quantile_type7_sorted(s, 0.7),
                                    quantile_type7_sorted(s, 0.9)};
  const BootstrapResult b = bootstrap_bands(y, grid);
  ASSERT_EQ(b.replicates, 1000);
  double worst = 0;
  for (size_t g = 0; g < grid.size(); ++g) {
    const double f = ecdf_sorted(s, grid[g]);
    EXPECT_EQ(b.cdf.estimate[g], f);
    const double exact = std::sqrt(f * (1 - f) / n);
    worst = std::max(worst, std::fabs(b.cdf.sd[g] / exact - 1));
    EXPECT_NEAR(b.cdf.sd[g], exact, 0.10 * exact) << "F = " << f;
    EXPECT_NEAR(b.cdf.upper[g] - b.cdf.estimate[g], 3 * b.cdf.sd[g], 1e-15);
  }
  std::printf("bootstrap sd of F*: worst relative error %.3f (R = 1000)\n", worst);
  // The median point: F_n = 0.5 exactly, band half-width 0.015 within 10 %.
  EXPECT_EQ(b.cdf.estimate[2], 0.5);
  EXPECT_NEAR(b.cdf.upper[2] - 0.5, 0.015, 0.0015);
  // Same seed, same bands; another stream, other bands.
  const BootstrapResult again = bootstrap_bands(y, grid);
  EXPECT_EQ(again.cdf.sd, b.cdf.sd);
  BootstrapOptions other;
  other.stream = 1;
  EXPECT_NE(bootstrap_bands(y, grid, paper_percentile_levels(), other).cdf.sd, b.cdf.sd);
}

TEST(Empirical, BootstrapPercentileIntervalAndMedianSd) {
  // With R = 5000 the replicates' 0.135 % and 99.865 % percentiles of F*(median) sit at
  // F -/+ 3 sd (F* ~ normal): that type-7 estimate has an sd of about
  // sqrt(p (1 - p)/R) / phi(3) = 0.12 sd, so 0.5 sd is a 4 sigma bound.
  const int n = 10000;
  const Eigen::VectorXd y = normal_sample(n, 78);
  const std::vector<double> s = sorted_copy(y);
  BootstrapOptions o;
  o.replicates = 5000;
  o.seed = 5;
  const BootstrapResult b = bootstrap_bands(y, {s[n / 2 - 1]}, {0.5}, o);
  const double sd = std::sqrt(0.25 / n);
  EXPECT_NEAR(b.cdf.pct_upper[0], 0.5 + 3 * sd, 0.5 * sd);
  EXPECT_NEAR(b.cdf.pct_lower[0], 0.5 - 3 * sd, 0.5 * sd);
  // The sample median's sd is asymptotically 1/(2 phi(0) sqrt n) = 0.012533 for N(0, 1); the
  // bootstrap variance of a median converges only at rate n^-1/4 (Hall and Martin 1988), ~10 %
  // at n = 10^4, so 25 % here.
  const double med_sd = std::sqrt(2 * M_PI) / 2 / std::sqrt(double(n));
  EXPECT_NEAR(b.percentiles.sd[0], med_sd, 0.25 * med_sd);
  EXPECT_EQ(b.percentiles.estimate[0], quantile_type7_sorted(s, 0.5));
}

TEST(Empirical, CdfBandsAreClippedAndOrdered) {
  const Eigen::VectorXd y = normal_sample(400, 3);
  const std::vector<double> grid = cdf_grid(y, 200);
  ASSERT_EQ(grid.size(), 200u);
  EXPECT_EQ(grid.front(), y.minCoeff());
  EXPECT_EQ(grid.back(), y.maxCoeff());
  const BootstrapResult b = bootstrap_bands(y, grid, paper_percentile_levels());
  for (size_t g = 0; g < grid.size(); ++g) {
    EXPECT_GE(b.cdf.lower[g], 0.0);
    EXPECT_LE(b.cdf.upper[g], 1.0);
    EXPECT_LE(b.cdf.lower[g], b.cdf.estimate[g]);
    EXPECT_GE(b.cdf.upper[g], b.cdf.estimate[g]);
  }
  // At the sample maximum every replicate has F* = 1: sd 0, band [1, 1].
  EXPECT_EQ(b.cdf.sd.back(), 0.0);
  EXPECT_EQ(b.cdf.lower.back(), 1.0);
  for (size_t k = 0; k < b.percentiles.at.size(); ++k) {
    EXPECT_LE(b.percentiles.pct_lower[k], b.percentiles.pct_upper[k]);
  }
}

TEST(Empirical, DkwFigures) {
  // Spec 2.4 [computed], 4 significant digits.
  EXPECT_NEAR(dkw_epsilon(10000, 0.05), 0.01358, 5e-6);
  EXPECT_NEAR(dkw_epsilon(10000, 0.0027), 0.01818, 5e-6);
  EXPECT_NEAR(dkw_epsilon(1000, 0.05), 0.04295, 5e-6);
  EXPECT_NEAR(dkw_epsilon(1000, 0.0027), 0.05748, 5e-6);
  EXPECT_THROW(dkw_epsilon(0, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace apsis::compute
