// Tests of compute/uq/distribution.h against SciPy (tests/fixtures/uq_oracle.json, made by
// tests/fixtures/make_uq_oracle.py) and closed forms.
#include "compute/uq/distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const nlohmann::json& oracle() {
  static const nlohmann::json j =
      test::load_json(test::source_dir() / "tests/fixtures/uq_oracle.json");
  return j;
}

double bound(const nlohmann::json& v, double inf) { return v.is_null() ? inf : v.get<double>(); }

Distribution from_json(const nlohmann::json& c) {
  const std::string kind = c["kind"];
  const auto& p = c["params"];
  if (kind == "normal") return Distribution::normal(p[0], p[1]);
  if (kind == "uniform") return Distribution::uniform(p[0], p[1]);
  if (kind == "truncated_normal") {
    return Distribution::truncated_normal(p[0], p[1], bound(p[2], -INFINITY),
                                          bound(p[3], INFINITY));
  }
  if (kind == "lognormal") return Distribution::lognormal(p[0], p[1]);
  if (kind == "log_uniform") return Distribution::log_uniform(p[0], p[1]);
  return Distribution::triangular(p[0], p[1], p[2]);
}

TEST(Distribution, MatchesScipy) {
  // SciPy's ppf/cdf are accurate to ~1e-13 relative here (truncnorm's ppf in SciPy 1.10 is the
  // least accurate: it inverts with a root finder in the tails); 1e-11 relative (absolute
  // 1e-13 for values near 0) leaves room for both sides' rounding, moments the same.
  double worst_q = 0, worst_f = 0, worst_m = 0;
  for (const auto& c : oracle()["distributions"]) {
    const Distribution d = from_json(c);
    EXPECT_EQ(d.kind_name(), c["kind"].get<std::string>());
    for (const auto& e : c["ppf"]) {
      const double u = e[0], want = e[1];
      const double err = std::fabs(d.quantile(u) - want) / std::max(1.0, std::fabs(want));
      worst_q = std::max(worst_q, err);
      EXPECT_LE(err, 1e-11) << d.describe() << " u = " << u;
      // Round trip through the CDF: F(F^-1(u)) = u, absolute in u (a uniform's x near its lower
      // end carries 1e-14 of its range, so relative accuracy in a tiny u is not available).
      EXPECT_NEAR(d.cdf(d.quantile(u)), u, 1e-13) << d.describe() << " u = " << u;
    }
    for (const auto& e : c["cdf"]) {
      const double x = e[0], want = e[1];
      const double err = std::fabs(d.cdf(x) - want);
      worst_f = std::max(worst_f, err);
      EXPECT_LE(err, 1e-13) << d.describe() << " x = " << x;
    }
    const double em =
        std::fabs(d.mean() - c["mean"].get<double>()) / std::max(1.0, std::fabs(d.mean()));
    const double es = std::fabs(d.sd() - c["sd"].get<double>()) / d.sd();
    worst_m = std::max({worst_m, em, es});
    EXPECT_LE(em, 1e-11) << d.describe();
    EXPECT_LE(es, 1e-11) << d.describe();
  }
  std::printf("distribution vs scipy: worst quantile %.3g, cdf %.3g, moments %.3g\n", worst_q,
              worst_f, worst_m);
}

TEST(Distribution, ClosedFormMoments) {
  // Uniform: sd = (b - a)/sqrt 12; triangular (0, 1, 3): mean 4/3, var (0 + 9 + 1 - 0 - 0 - 3)/18.
  EXPECT_DOUBLE_EQ(Distribution::uniform(-180, 180).sd(), 360 / std::sqrt(12.0));
  EXPECT_DOUBLE_EQ(Distribution::triangular(0, 1, 3).mean(), 4.0 / 3.0);
  EXPECT_NEAR(Distribution::triangular(0, 1, 3).sd(), std::sqrt(7.0 / 18.0), 1e-15);
  // Lognormal from the moments of the variable itself gives those moments back.
  const Distribution ln = Distribution::lognormal_from_moments(1.0, 0.05);
  EXPECT_NEAR(ln.mean(), 1.0, 1e-15);
  EXPECT_NEAR(ln.sd(), 0.05, 1e-15);
  // Symmetric truncation at +/- 2 sd: mean mu; var = 1 - 2*2 phi(2)/(2 Phi(2) - 1).
  const Distribution tn = Distribution::truncated_normal(5, 2, 1, 9);
  const double phi2 = std::exp(-2.0) / std::sqrt(2 * M_PI), z = std::erf(2 / std::sqrt(2.0));
  EXPECT_NEAR(tn.mean(), 5.0, 1e-14);
  EXPECT_NEAR(tn.sd(), 2 * std::sqrt(1 - 4 * phi2 / z), 1e-14);
}

TEST(Distribution, GermMaps) {
  // The isoprobabilistic map is measure preserving: G(to_germ(x)) = F(x), and from_germ
  // inverts it. Normal and uniform maps are the affine closed forms of the brief.
  const Distribution n = Distribution::normal(2, 0.5);
  EXPECT_EQ(n.germ(), Germ::Hermite);
  EXPECT_DOUBLE_EQ(n.to_germ(3.0), 2.0);
  const Distribution u = Distribution::uniform(-180, 180);
  EXPECT_EQ(u.germ(), Germ::Legendre);
  EXPECT_DOUBLE_EQ(u.to_germ(90.0), 0.5);
  EXPECT_DOUBLE_EQ(u.from_germ(-1.0), -180.0);
  const Distribution ds[] = {n,
                             u,
                             Distribution::truncated_normal(0, 1, -1, 2.5),
                             Distribution::lognormal(0.2, 0.3),
                             Distribution::triangular(-1, 0.5, 2),
                             Distribution::log_uniform(10, 2000)};
  for (const Distribution& d : ds) {
    for (double v : {0.01, 0.2, 0.5, 0.7, 0.99}) {
      const double x = d.quantile(v);
      const double xi = d.to_germ(x);
      const double g =
          d.germ() == Germ::Hermite ? 0.5 * std::erfc(-xi / std::sqrt(2.0)) : 0.5 * (xi + 1);
      EXPECT_NEAR(g, v, 1e-13) << d.describe();
      EXPECT_NEAR(d.from_germ(xi), x, 1e-12 * std::max(1.0, std::fabs(x))) << d.describe();
    }
  }
  EXPECT_EQ(Distribution::lognormal(0, 1).germ(), Germ::Hermite);
  EXPECT_EQ(Distribution::truncated_normal(0, 1, 0, 1).germ(), Germ::Hermite);
  EXPECT_EQ(Distribution::triangular(0, 0, 1).germ(), Germ::Legendre);
  // A fixed value: every u gives the value, and the germ map is the constant.
  const Distribution f = Distribution::fixed(12.5);
  EXPECT_EQ(f.quantile(0.0), 12.5);
  EXPECT_EQ(f.quantile(0.7), 12.5);
  EXPECT_EQ(f.cdf(12.4), 0.0);
  EXPECT_EQ(f.cdf(12.5), 1.0);
  EXPECT_EQ(f.mean(), 12.5);
  EXPECT_EQ(f.sd(), 0.0);
  EXPECT_EQ(f.to_germ(12.5), 0.0);
  EXPECT_EQ(f.from_germ(0.3), 12.5);
}

TEST(Distribution, FarUpperTruncationKeepsDigits) {
  // N(0,1) on [8, 9]: Phi(8) rounds to 1 - 6e-16, so a naive Phi-based quantile would return
  // garbage; the upper-tail form must give the median Q^-1((Q(8) + Q(9))/2) (Q = 1 - Phi).
  const Distribution d = Distribution::truncated_normal(0, 1, 8, 9);
  const double q8 = 0.5 * std::erfc(8 / std::sqrt(2.0)), q9 = 0.5 * std::erfc(9 / std::sqrt(2.0));
  const double med = d.quantile(0.5);
  EXPECT_NEAR(0.5 * std::erfc(med / std::sqrt(2.0)), 0.5 * (q8 + q9), 1e-13 * q8);
  EXPECT_GT(med, 8.0);
  EXPECT_LT(med, 9.0);
  EXPECT_NEAR(d.cdf(med), 0.5, 1e-13);
}

TEST(Distribution, DescribeAndErrors) {
  EXPECT_EQ(Distribution::normal(0, 0.3).describe(), "N(0, 0.3)");
  EXPECT_EQ(Distribution::uniform(-180, 180).describe(), "U(-180, 180)");
  EXPECT_EQ(Distribution::triangular(0, 1, 3).describe(), "Tri(0, 1, 3)");
  EXPECT_EQ(Distribution::truncated_normal(0, 1, -2, 3).describe(), "TN(0, 1, [-2, 3])");
  EXPECT_EQ(Distribution::lognormal(0, 0.1).describe(), "LN(0, 0.1)");
  EXPECT_EQ(Distribution::log_uniform(10, 2000).describe(), "LU(10, 2000)");
  EXPECT_EQ(Distribution::fixed(15).describe(), "15");
  EXPECT_EQ(to_json(Distribution::fixed(15))["parameters"].size(), 1u);
  EXPECT_EQ(to_json(Distribution::log_uniform(1, 2))["kind"], "log_uniform");
  EXPECT_THROW(Distribution::log_uniform(0, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::log_uniform(2, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::fixed(NAN), std::invalid_argument);
  const nlohmann::json j = to_json(Distribution::truncated_normal(0, 1, -INFINITY, 2));
  EXPECT_EQ(j["kind"], "truncated_normal");
  EXPECT_EQ(j["parameters"].size(), 4u);
  EXPECT_TRUE(j["parameters"][2].is_null());
  EXPECT_EQ(j["germ"], "hermite");
  EXPECT_THROW(Distribution::normal(0, 0), std::invalid_argument);
  EXPECT_THROW(Distribution::normal(0, -1), std::invalid_argument);
  EXPECT_THROW(Distribution::normal(NAN, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::uniform(1, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::truncated_normal(0, 1, 2, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::truncated_normal(0, 1, 50, 60), std::invalid_argument);  // P ~ 1e-545
  EXPECT_THROW(Distribution::lognormal(0, 0), std::invalid_argument);
  EXPECT_THROW(Distribution::lognormal_from_moments(-1, 1), std::invalid_argument);
  EXPECT_THROW(Distribution::triangular(0, 4, 3), std::invalid_argument);
  EXPECT_THROW(Distribution::normal(0, 1).quantile(1.5), std::invalid_argument);
  try {
    Distribution::normal(0, -2);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apsis::compute
