// Tests of compute/stats/goodness_of_fit.h against SciPy (kstest, cramervonmises, chi2), an
// mpmath/Monte Carlo oracle for Anderson-Darling (tests/fixtures/kolmogorov_oracle.json, made by
// tests/fixtures/make_kolmogorov_oracle.py) and Stephens' published asymptotic points.
#include "compute/stats/goodness_of_fit.h"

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

TEST(GoodnessOfFit, ChiSquaredMatchesScipy) {
  // scipy.stats.chi2 ppf (relative), cdf (absolute) and sf (relative, far tail included).
  double worst_q = 0, worst_sf = 0;
  for (const auto& c : oracle()["chi2"]) {
    const double nu = c["nu"];
    if (c.contains("q")) {
      const double q = c["q"], got = chi_squared_quantile(nu, c["p"]);
      const double e = std::fabs(got - q) / q;
      worst_q = std::max(worst_q, e);
      EXPECT_LE(e, 1e-12) << "nu=" << nu << " p=" << c["p"];
    } else {
      const double x = c["x"], cdf = c["cdf"], sf = c["sf"];
      EXPECT_NEAR(chi_squared_cdf(nu, x), cdf, 1e-15) << "nu=" << nu << " x=" << x;
      const double e = std::fabs(chi_squared_sf(nu, x) - sf) / sf;
      worst_sf = std::max(worst_sf, e);
      EXPECT_LE(e, 1e-12) << "nu=" << nu << " x=" << x;
    }
  }
  std::printf("[worst] chi2 quantile rel %.2e, sf rel %.2e\n", worst_q, worst_sf);
}

TEST(GoodnessOfFit, StatisticsAndPValuesMatchOracles) {
  double wd = 0, wpk = 0, ww = 0, wpc = 0, wa = 0, wpa = 0;
  for (const auto& c : oracle()["gof"]) {
    const double nu = c["nu"];
    const std::vector<double> x = c["x"];
    const auto F = [nu](double t) { return chi_squared_cdf(nu, t); };
    const GofResult ks = gof_test(EdfStatistic::ks, x, F);
    const GofResult cvm = gof_test(EdfStatistic::cvm, x, F);
    const GofResult ad = gof_test(EdfStatistic::ad, x, F);
    // scipy.stats.kstest(method="exact"): statistic and p-value (exact Kolmogorov).
    const double ks_p = c["ks_p"], cvm_p = c["cvm_p"], ad_p = c["ad_p_mc"], ad_se = c["ad_p_se"];
    wd = std::max(wd, std::fabs(ks.statistic - c["ks_d"].get<double>()));
    wpk = std::max(wpk, std::fabs(ks.p_value - ks_p) / ks_p);
    EXPECT_NEAR(ks.statistic, c["ks_d"].get<double>(), 1e-14);
    EXPECT_NEAR(ks.p_value, ks_p, 1e-10 * ks_p);
    // scipy.stats.cramervonmises: the same Csorgo-Faraway expansion, whose series SciPy stops
    // at terms below 1e-7: tolerance 1e-6 on p.
    ww = std::max(ww, std::fabs(cvm.statistic - c["cvm_w2"].get<double>()));
    wpc = std::max(wpc, std::fabs(cvm.p_value - cvm_p));
    EXPECT_NEAR(cvm.statistic, c["cvm_w2"].get<double>(), 1e-13);
    EXPECT_NEAR(cvm.p_value, cvm_p, 1e-6);
    // A^2 from the mpmath formula; its p-value against a 10^6-sample Monte Carlo of the fully
    // specified case: within 4 standard errors (+ 2e-5 for Marsaglia's stated accuracy).
    wa = std::max(wa, std::fabs(ad.statistic - c["ad_a2"].get<double>()));
    wpa = std::max(wpa, std::fabs(ad.p_value - ad_p) / std::max(ad_se, 1e-6));
    EXPECT_NEAR(ad.statistic, c["ad_a2"].get<double>(), 1e-12);
    EXPECT_NEAR(ad.p_value, ad_p, 4 * ad_se + 2e-5) << "n=" << c["n"];
  }
  std::printf(
      "[worst] KS D abs %.2e p rel %.2e; CvM W2 abs %.2e p abs %.2e; AD A2 abs %.2e, "
      "p off by %.2f Monte Carlo standard errors\n",
      wd, wpk, ww, wpc, wa, wpa);
}

TEST(GoodnessOfFit, AsymptoticPoints) {
  // D'Agostino & Stephens (1986) Table 4.2, case 0 (fully specified), n = infinity: upper-tail
  // points of W^2 (0.347, 0.461, 0.743 at 10, 5, 1 %), given to 3 decimals. At n = 10^6 the
  // finite-n terms are negligible; tolerance: what a 5e-4 change of the point moves p.
  EXPECT_NEAR(cvm_pvalue(1000000, 0.347), 0.10, 3e-4);
  EXPECT_NEAR(cvm_pvalue(1000000, 0.461), 0.05, 2e-4);
  EXPECT_NEAR(cvm_pvalue(1000000, 0.743), 0.01, 1e-4);
  // The A^2 limit against Imhof's inversion of sum Y_j^2 / (j (j+1)) (fixture "ad_limit";
  // the table's rounded 3.857 is in truth the 1.024 % point): Marsaglia's short form, 3e-5.
  double worst = 0;
  for (const auto& c : oracle()["ad_limit"]) {
    const double e = std::fabs(ad_pvalue(1000000000, c["a2"]) - c["sf"].get<double>());
    worst = std::max(worst, e);
    EXPECT_LE(e, 3e-5) << "A2 = " << c["a2"];
  }
  std::printf("[worst] AD limit vs Imhof: abs %.2e\n", worst);
  // Critical values invert the p-values.
  for (const int n : {5, 10, 18, 50}) {
    for (const double a : {0.10, 0.05, 0.01}) {
      for (const EdfStatistic s : {EdfStatistic::ks, EdfStatistic::cvm, EdfStatistic::ad}) {
        const double c = edf_critical_value(s, n, a);
        EXPECT_NEAR(edf_pvalue(s, n, c), a, 1e-9) << edf_statistic_name(s) << " n=" << n;
      }
    }
  }
}

TEST(GoodnessOfFit, SmallCases) {
  // n = 1, u = 0.3: D = 0.7, W^2 = 1/12 + 0.04, A^2 = -1 - ln 0.3 - ln 0.7.
  EXPECT_NEAR(ks_statistic_sorted({0.3}), 0.7, 1e-16);
  EXPECT_NEAR(cvm_statistic_sorted({0.3}), 1.0 / 12 + 0.04, 1e-16);
  EXPECT_NEAR(ad_statistic_sorted({0.3}), -1 - std::log(0.3) - std::log(0.7), 1e-15);
  EXPECT_TRUE(std::isinf(ad_statistic_sorted({0.0, 0.5})));
  EXPECT_EQ(ad_pvalue(2, std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(parse_edf_statistic("cvm"), EdfStatistic::cvm);
  EXPECT_FALSE(parse_edf_statistic("chi"));
  EXPECT_THROW(chi_squared_cdf(0, 1), InputError);
}

}  // namespace
}  // namespace apsis::compute
