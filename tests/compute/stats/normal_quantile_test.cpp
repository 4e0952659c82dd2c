// Tests of normal_quantile / normal_cdf (compute/stats/normal.h) against the spec's oracles
// (../shared/specs/uq-mav.md 2.1) and 50-digit mpmath values (tests/fixtures/uq_oracle.json, made
// by tests/fixtures/make_uq_oracle.py).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "compute/stats/normal.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const nlohmann::json& oracle() {
  static const nlohmann::json j =
      test::load_json(test::source_dir() / "tests/fixtures/uq_oracle.json");
  return j;
}

TEST(NormalQuantile, SpecOracles) {
  // Spec 2.1 [computed], 10 significant digits: tolerance half a unit of the last digit.
  EXPECT_NEAR(normal_quantile(0.975), 1.959963985, 5e-10);
  EXPECT_NEAR(normal_quantile(0.995), 2.575829304, 5e-10);
  EXPECT_NEAR(normal_quantile(0.99865), 2.999976993, 5e-10);
  EXPECT_NEAR(normal_cdf(3.0), 0.998650102, 5e-10);
}

TEST(NormalQuantile, MatchesMpmath) {
  // AS 241 is designed to ~1e-16 relative; with rounding in the rational evaluation we allow
  // 4 ulp-ish (1e-15 relative) over p in [1e-300, 1 - 1e-16].
  double worst = 0;
  for (const auto& c : oracle()["normal_quantile"]) {
    const double p = c["p"], x = c["x"];
    const double got = normal_quantile(p);
    const double rel = std::fabs(got - x) / std::max(std::fabs(x), 1e-300);
    worst = std::max(worst, x == 0 ? std::fabs(got) : rel);
    EXPECT_LE(x == 0 ? std::fabs(got) : rel, 1e-15)
        << "p = " << p << " got " << got << " want " << x;
  }
  std::printf("normal_quantile: worst relative error %.3g over %zu points\n", worst,
              oracle()["normal_quantile"].size());
}

TEST(NormalQuantile, CdfMatchesMpmath) {
  // 0.5 erfc(-x/sqrt 2) with the argument's rounding corrected: glibc's erfc is within a few
  // ulps, so 2e-15 relative down to x = -37.5 (Phi ~ 5e-308, still a normal double).
  double worst = 0;
  for (const auto& c : oracle()["normal_cdf"]) {
    const double x = c["x"], want = c["cdf"];
    worst = std::max(worst, std::fabs(normal_cdf(x) - want) / want);
    EXPECT_LE(std::fabs(normal_cdf(x) - want), 2e-15 * want) << x;
  }
  std::printf("normal_cdf: worst relative error %.3g\n", worst);
  EXPECT_EQ(normal_cdf(-INFINITY), 0.0);
  EXPECT_EQ(normal_cdf(INFINITY), 1.0);
  EXPECT_TRUE(std::isnan(normal_cdf(NAN)));
}

TEST(NormalQuantile, EdgesAndSymmetry) {
  EXPECT_EQ(normal_quantile(0.0), -INFINITY);
  EXPECT_EQ(normal_quantile(1.0), INFINITY);
  EXPECT_TRUE(std::isnan(normal_quantile(-0.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(1.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(NAN)));
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  // p = k/1024 and 1 - p are exact doubles: the algorithm is odd about 1/2 by construction.
  for (int k = 1; k < 1024; ++k) {
    const double p = k / 1024.0;
    EXPECT_EQ(normal_quantile(1.0 - p), -normal_quantile(p)) << p;
  }
}

TEST(NormalQuantile, RoundTripThroughCdf) {
  // Phi(Phi^-1(p)) = p: relative 1e-14 is the CDF's accuracy times the condition number
  // |x phi(x) / Phi(x)| (< 40 at p = 1e-300 in the lower tail), checked on a log grid.
  for (double lp = -300; lp <= -0.31; lp += 0.5) {
    const double p = std::pow(10.0, lp);
    const double x = normal_quantile(p);
    const double cond =
        std::max(1.0, std::fabs(x) * std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI) / p);
    EXPECT_LE(std::fabs(normal_cdf(x) - p), 2e-15 * cond * p) << p;
  }
}

}  // namespace
}  // namespace apsis::compute
