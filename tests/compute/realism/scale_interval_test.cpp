// Tests of compute/realism/scale_interval.h: the closed-form KS inversion against SciPy brute
// force (tests/fixtures/kolmogorov_oracle.json "interval", made by
// tests/fixtures/make_kolmogorov_oracle.py) and against a fine scan of the statistic over k.
#include "compute/realism/scale_interval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/stats/random.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

std::vector<double> chi2_samples(uint64_t seed, int n, int nu, double k) {
  Xoshiro256pp g(seed);
  std::vector<double> s(n);
  for (double& x : s) {
    double m2 = 0;
    for (int j = 0; j < nu; ++j) {
      const double z = standard_normal(g, ziggurat_tables());
      m2 += z * z;
    }
    x = k * k * m2;
  }
  return s;
}

TEST(ScaleInterval, WorkedIntervalsFromScipy) {
  // k_min, k_max by SciPy brute force (log-grid scan of kstest(s/k^2, chi2(nu)).statistic
  // against kstwo.isf, ends bisected to 1e-14); SciPy's isf is good to ~1e-12 in D.
  const auto j = test::load_json(test::source_dir() / "tests/fixtures/kolmogorov_oracle.json");
  double worst = 0;
  for (const auto& c : j["interval"]) {
    ScaleIntervalOptions o;
    o.nu = c["nu"];
    o.alpha = c["alpha"];
    const ScaleInterval r = scale_interval(c["samples"].get<std::vector<double>>(), o);
    const double kmin = c["k_min"], kmax = c["k_max"];
    EXPECT_NEAR(r.d_crit, c["d_crit"].get<double>(), 1e-11);
    EXPECT_NEAR(r.k_min, kmin, 1e-9 * kmin) << "seed " << c["seed"];
    EXPECT_NEAR(r.k_max, kmax, 1e-9 * kmax) << "seed " << c["seed"];
    EXPECT_TRUE(r.consistent);
    worst = std::max({worst, std::fabs(r.k_min - kmin) / kmin, std::fabs(r.k_max - kmax) / kmax});
  }
  std::printf("[worst] KS interval vs SciPy brute force: rel %.2e\n", worst);
}

// Checks [k_min, k_max] against a fine log scan of the statistic: inside accepted, just outside
// rejected, and no accepted grid point outside.
void check_against_scan(const std::vector<double>& s, const ScaleIntervalOptions& o,
                        double& worst_edge) {
  const ScaleInterval r = scale_interval(s, o);
  ASSERT_TRUE(r.consistent);
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  const auto stat = [&](double k) { return edf_statistic_at_scale(o.statistic, sorted, o.nu, k); };
  const double lo = std::log(r.k_min / 3), hi = std::log(r.k_max * 3);
  const int m = 6000;
  double first = NAN, last = NAN;
  for (int i = 0; i <= m; ++i) {
    const double k = std::exp(lo + (hi - lo) * i / m);
    if (stat(k) <= r.d_crit) {
      if (std::isnan(first)) first = k;
      last = k;
    }
  }
  const double step = std::exp((hi - lo) / m) - 1;  // relative grid spacing
  EXPECT_LE(r.k_min, first * (1 + 1e-12));
  EXPECT_GE(r.k_min, first / (1 + step) * (1 - 1e-12));
  EXPECT_GE(r.k_max, last * (1 - 1e-12));
  EXPECT_LE(r.k_max, last * (1 + step) * (1 + 1e-12));
  // The ends are the boundary to 1e-8 relative.
  EXPECT_GT(stat(r.k_min * (1 - 1e-8)), r.d_crit);
  EXPECT_LE(stat(r.k_min * (1 + 1e-8)), r.d_crit * (1 + 1e-12));
  EXPECT_LE(stat(r.k_max * (1 - 1e-8)), r.d_crit * (1 + 1e-12));
  EXPECT_GT(stat(r.k_max * (1 + 1e-8)), r.d_crit);
  worst_edge = std::max(worst_edge, std::fabs(stat(r.k_min) - r.d_crit));
  // k_hat minimises the statistic: no grid point does better.
  for (int i = 0; i <= 400; ++i) {
    const double k = std::exp(lo + (hi - lo) * i / 400);
    EXPECT_GE(stat(k), r.stat_min - 1e-12);
  }
  EXPECT_TRUE(r.unimodal) << edf_statistic_name(o.statistic);
}

TEST(ScaleInterval, InversionMatchesBruteForceScan) {
  double worst = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    for (const EdfStatistic st : {EdfStatistic::ks, EdfStatistic::cvm, EdfStatistic::ad}) {
      const int n = 5 + static_cast<int>(seed * 7 % 40);
      const int nu = seed % 3 == 0 ? 2 : 3;
      ScaleIntervalOptions o;
      o.nu = nu;
      o.alpha = seed % 2 ? 0.05 : 0.10;
      o.statistic = st;
      SCOPED_TRACE(std::string(edf_statistic_name(st)) + " seed " + std::to_string(seed));
      check_against_scan(chi2_samples(seed, n, nu, 0.5 + 0.2 * seed), o, worst);
    }
  }
  std::printf("[worst] |statistic(k_min) - d_crit| = %.2e\n", worst);
}

TEST(ScaleInterval, KsHatAndMoments) {
  // s = {1, 2, 3} with nu = 3: k_mom = sqrt(2 / 3).
  const ScaleInterval r = scale_interval({3, 1, 2});
  EXPECT_NEAR(r.k_hat_mom, std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_EQ(r.samples, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(r.n, 3);
  EXPECT_LE(r.k_min, r.k_hat_ks);
  EXPECT_LE(r.k_hat_ks, r.k_max);
  // D at k = 1 by hand: u = F(1), F(2), F(3) of chi2(3).
  const std::vector<double> u = {chi_squared_cdf(3, 1), chi_squared_cdf(3, 2),
                                 chi_squared_cdf(3, 3)};
  EXPECT_NEAR(r.d_at_1, ks_statistic_sorted(u), 1e-16);
  EXPECT_NEAR(r.p_at_1, edf_pvalue(EdfStatistic::ks, 3, r.d_at_1), 1e-16);
}

TEST(ScaleInterval, NoSingleScaleIsReportedNotClamped) {
  // Half the errors far too small, half far too large: no k fits both.
  std::vector<double> s;
  for (int i = 0; i < 10; ++i) s.push_back(1e-4 * (1 + i));
  for (int i = 0; i < 10; ++i) s.push_back(1e4 * (1 + i));
  const ScaleInterval r = scale_interval(s);
  EXPECT_FALSE(r.consistent);
  EXPECT_GT(r.k_min, r.k_max);
  EXPECT_FALSE(r.warnings.empty());
  const nlohmann::json j = to_json(r);
  EXPECT_GT(j["k_min"].get<double>(), j["k_max"].get<double>());
  ScaleIntervalOptions o;
  o.statistic = EdfStatistic::cvm;
  const ScaleInterval c = scale_interval(s, o);
  EXPECT_FALSE(c.consistent);
  EXPECT_TRUE(to_json(c)["k_min"].is_null());
}

TEST(ScaleInterval, JsonContract) {
  const nlohmann::json j = to_json(scale_interval(chi2_samples(7, 15, 3, 1.2)));
  for (const char* k : {"n", "alpha", "d_crit", "k_min", "k_max", "k_hat_ks", "k_hat_mom", "d_at_1",
                        "p_at_1", "consistent", "statistic", "nu", "samples"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["statistic"], "ks");
  EXPECT_EQ(j["samples"].size(), 15u);
  EXPECT_TRUE(std::is_sorted(j["samples"].begin(), j["samples"].end()));
}

TEST(ScaleInterval, BadInput) {
  EXPECT_THROW(scale_interval({}), InputError);
  EXPECT_THROW(scale_interval({1.0, -1.0}), InputError);
  EXPECT_THROW(scale_interval({0.0, 0.0}), InputError);
  EXPECT_THROW(scale_interval({1.0, NAN}), InputError);
  ScaleIntervalOptions o;
  o.alpha = 1.5;
  EXPECT_THROW(scale_interval({1.0, 2.0}, o), InputError);
}

}  // namespace
}  // namespace apsis::compute
