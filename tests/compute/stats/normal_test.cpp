// Tests of compute/stats/normal.h against closed forms and identities.
#include "compute/stats/normal.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apsis::compute {
namespace {

TEST(Normal, UpperTailMatchesErfc) {
  for (const double z : {-8.0, -1.0, 0.0, 0.5, 3.0, 10.0, 20.0, 30.0}) {
    const double expected = std::log(0.5 * std::erfc(z / std::sqrt(2.0)));
    EXPECT_NEAR(log_normal_upper_tail(z), expected, 1e-13 * std::max(1.0, std::fabs(expected)))
        << z;
  }
}

TEST(Normal, FarTailAsymptote) {
  // Q(z) ~ phi(z)/z (1 - 1/z^2 + 3/z^4 - 15/z^6): at z = 40 the next term is 105/z^8 ~ 2e-11.
  const double z = 40.0;
  const double approx = -0.5 * z * z - std::log(z) - 0.5 * std::log(2 * M_PI) +
                        std::log(1 - 1 / (z * z) + 3 / std::pow(z, 4) - 15 / std::pow(z, 6));
  EXPECT_NEAR(log_normal_upper_tail(z), approx, 1e-10);
  // Continuity across the switch between erfc and the asymptotic series (x = z/sqrt2 = 25).
  const double zs = 25.0 * std::sqrt(2.0);
  EXPECT_NEAR(log_normal_upper_tail(zs * (1 - 1e-12)), log_normal_upper_tail(zs * (1 + 1e-12)),
              1e-8);
}

TEST(Normal, IntervalIdentities) {
  // Narrow interval: P(u < Z < u + w) ~ w phi(u + w/2) for tiny w, relative ~ w^2.
  const double u = 3.0, v = u + 1e-9, w = v - u;  // w as represented
  const double narrow = log_normal_interval(u, v);
  const double mid = u + w / 2;
  EXPECT_NEAR(narrow, std::log(w) - 0.5 * mid * mid - 0.5 * std::log(2 * M_PI), 1e-14);
  // Symmetric interval: P(-a < Z < a) = erf(a / sqrt2).
  EXPECT_NEAR(std::exp(log_normal_interval(-1.5, 1.5)), std::erf(1.5 / std::sqrt(2.0)), 1e-15);
  // Upper tail split: P(u, v) + P(v, inf) = P(u, inf).
  const double a = std::exp(log_normal_interval(5.0, 6.0));
  const double b = std::exp(log_normal_upper_tail(6.0));
  EXPECT_NEAR((a + b) / std::exp(log_normal_upper_tail(5.0)), 1.0, 1e-14);
  // Mirror symmetry and empty intervals.
  EXPECT_DOUBLE_EQ(log_normal_interval(-6, -5), log_normal_interval(5, 6));
  EXPECT_EQ(log_normal_interval(1, 1), -INFINITY);
  EXPECT_EQ(log_normal_interval(-INFINITY, INFINITY), 0.0);
}

}  // namespace
}  // namespace apsis::compute
