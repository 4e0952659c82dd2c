// Tests of compute/stats/kolmogorov.h against the spec's oracles and SciPy/mpmath
// (tests/fixtures/kolmogorov_oracle.json, made by tests/fixtures/make_kolmogorov_oracle.py).
#include "compute/stats/kolmogorov.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compute/core/input_error.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const nlohmann::json& oracle() {
  static const nlohmann::json j =
      test::load_json(test::source_dir() / "tests/fixtures/kolmogorov_oracle.json");
  return j;
}

TEST(Kolmogorov, SpecOracle) {
  // ../shared/specs/scaled-pc-realism-manoeuvre.md 3.4 [O]: K_10(0.274) = 0.6284796154565043.
  EXPECT_NEAR(kolmogorov_cdf(10, 0.274), 0.6284796154565043, 2e-15);
  EXPECT_NEAR(kolmogorov_cdf_mtw(10, 0.274), 0.6284796154565043, 2e-15);
  EXPECT_NEAR(kolmogorov_pvalue(10, 0.274), 1 - 0.6284796154565043, 2e-15);
}

TEST(Kolmogorov, SpecCriticalValueTable) {
  // Spec 3.4 [O], exact D_crit(n, alpha) rounded to 5 decimals: tolerance half a unit of the
  // last digit.
  struct Row {
    int n;
    double a10, a05, a01;
  };
  const Row rows[] = {{3, 0.63604, 0.70760, 0.82900},  {5, 0.50945, 0.56328, 0.66853},
                      {8, 0.40962, 0.45427, 0.54179},  {10, 0.36866, 0.40925, 0.48893},
                      {15, 0.30397, 0.33760, 0.40420}, {20, 0.26473, 0.29408, 0.35241},
                      {30, 0.21756, 0.24170, 0.28986}, {50, 0.16959, 0.18841, 0.22604},
                      {100, 0.12066, 0.13403, 0.16081}};
  for (const Row& r : rows) {
    EXPECT_NEAR(kolmogorov_critical_value(r.n, 0.10), r.a10, 5e-6) << r.n;
    EXPECT_NEAR(kolmogorov_critical_value(r.n, 0.05), r.a05, 5e-6) << r.n;
    EXPECT_NEAR(kolmogorov_critical_value(r.n, 0.01), r.a01, 5e-6) << r.n;
  }
}

TEST(Kolmogorov, MatchesScipyKstwo) {
  // scipy.stats.kstwo cdf and sf (SciPy 1.10): exact methods for n <= 140; for larger n SciPy
  // itself uses the Pelz-Good series in part of the range, so the tolerance there is that of
  // Pelz-Good (measured against the exact matrix method below).
  double worst_small_cdf = 0, worst_small_sf = 0, worst_large = 0;
  for (const auto& c : oracle()["kstwo"]) {
    const int n = c["n"];
    const double d = c["d"], cdf = c["cdf"], sf = c["sf"];
    const double got_cdf = kolmogorov_cdf(n, d), got_sf = kolmogorov_pvalue(n, d);
    if (n <= 140) {
      const double ec = std::fabs(got_cdf - cdf);
      const double es = sf > 0 ? std::fabs(got_sf - sf) / sf : std::fabs(got_sf);
      worst_small_cdf = std::max(worst_small_cdf, ec);
      worst_small_sf = std::max(worst_small_sf, es);
      EXPECT_LE(ec, 5e-14) << "n=" << n << " d=" << d;
      EXPECT_LE(es, 1e-10) << "n=" << n << " d=" << d << " sf=" << sf;
    } else {
      const double e = std::max(std::fabs(got_cdf - cdf), std::fabs(got_sf - sf));
      worst_large = std::max(worst_large, e);
      EXPECT_LE(e, 2e-6) << "n=" << n << " d=" << d;
    }
  }
  std::printf("[worst] vs kstwo n<=140: cdf abs %.2e, sf rel %.2e; n>140: abs %.2e\n",
              worst_small_cdf, worst_small_sf, worst_large);
}

TEST(Kolmogorov, MatchesMultiprecisionMtw) {
  // The MTW formula in 60-digit mpmath (exact to 1e-50): cdf absolute, p-value relative
  // (including the 2 S_n upper-tail region, n d^2 >= 4).
  double worst_cdf = 0, worst_sf = 0;
  for (const auto& c : oracle()["mtw_mp"]) {
    const int n = c["n"];
    const double d = c["d"], cdf = c["cdf"], sf = c["sf"];
    const double ec = std::fabs(kolmogorov_cdf(n, d) - cdf);
    const double es = std::fabs(kolmogorov_pvalue(n, d) - sf) / sf;
    worst_cdf = std::max(worst_cdf, ec);
    worst_sf = std::max(worst_sf, es);
    EXPECT_LE(ec, 5e-14) << "n=" << n << " d=" << d;
    EXPECT_LE(es, 5e-11) << "n=" << n << " d=" << d << " sf=" << sf;
    if (n <= 1000) {
      EXPECT_NEAR(kolmogorov_cdf_mtw(n, d), cdf, 5e-14) << "mtw n=" << n << " d=" << d;
    }
  }
  std::printf("[worst] vs mpmath MTW: cdf abs %.2e, sf rel %.2e\n", worst_cdf, worst_sf);
}

TEST(Kolmogorov, CriticalValuesMatchScipy) {
  // kstwo.isf(alpha, n); SciPy solves to about 1e-12. For n > 140 SciPy evaluates the CDF by
  // Pelz-Good where apsis still uses the exact matrix (floor(n d) < 64), so the tolerance there
  // is Pelz-Good's error in d at these n (measured up to 5e-7 at n = 141).
  double worst = 0;
  for (const auto& c : oracle()["critical"]) {
    const int n = c["n"];
    const double a = c["alpha"], d = c["d_crit"];
    const double e = std::fabs(kolmogorov_critical_value(n, a) - d);
    worst = std::max(worst, n <= 140 ? e : 0.0);
    EXPECT_LE(e, n <= 140 ? 1e-10 : 1e-6) << "n=" << n << " alpha=" << a;
  }
  std::printf("[worst] D_crit vs kstwo.isf n<=140: %.2e\n", worst);
}

TEST(Kolmogorov, PelzGoodRegionAgainstExactMatrix) {
  // For n > 1000 and floor(n d) >= 64 the CDF comes from Pelz-Good: check it against the
  // matrix method at n = 1100..3000, where the matrix is still affordable.
  double worst = 0;
  for (const int n : {1100, 2000, 3000}) {
    for (const double c : {1.0, 1.2, 1.36, 1.5, 1.63, 1.8}) {
      const double d = c / std::sqrt(static_cast<double>(n));
      if (std::floor(n * d) < 64) continue;
      const double e = std::fabs(kolmogorov_cdf(n, d) - kolmogorov_cdf_mtw(n, d));
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-7) << "n=" << n << " d=" << d;
    }
  }
  std::printf("[worst] Pelz-Good vs exact matrix, n = 1100..3000: %.2e\n", worst);
}

TEST(Kolmogorov, EdgesAndLargeN) {
  EXPECT_EQ(kolmogorov_cdf(5, 0.1), 0.0);  // n d <= 1/2
  // Ruben-Gambino: n!/n^n (2nd - 1)^n.
  EXPECT_NEAR(kolmogorov_cdf(4, 0.2), 24.0 / 256.0 * std::pow(0.6, 4), 1e-16);
  // n = 1: D = max(u, 1 - u), P(D <= d) = 2d - 1.
  EXPECT_NEAR(kolmogorov_cdf(1, 0.8), 0.6, 1e-15);
  EXPECT_NEAR(kolmogorov_critical_value(1, 0.05), 0.975, 1e-14);
  EXPECT_EQ(kolmogorov_pvalue(10, 1.0), 0.0);
  EXPECT_EQ(kolmogorov_pvalue(10, 0.0), 1.0);
  // Far upper tail keeps its digits: p = 2 (1 - d)^n for d >= 1 - 1/n.
  EXPECT_NEAR(kolmogorov_pvalue(50, 0.99) / (2 * std::pow(0.01, 50)), 1.0, 1e-13);
  // n = 10^5: the critical value round-trips and lies near the asymptotic c_alpha / sqrt(n).
  const double d = kolmogorov_critical_value(100000, 0.05);
  EXPECT_NEAR(kolmogorov_pvalue(100000, d), 0.05, 1e-9);
  EXPECT_NEAR(d * std::sqrt(1e5), 1.358099, 2e-3);
  EXPECT_THROW(kolmogorov_cdf(0, 0.5), InputError);
  EXPECT_THROW(kolmogorov_critical_value(10, 0.0), InputError);
}

}  // namespace
}  // namespace apsis::compute
