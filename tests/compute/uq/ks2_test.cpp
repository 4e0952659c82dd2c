// Tests of compute/uq/ks2.h against the spec's tables (../shared/specs/uq-mav.md 2.5, 3.4), exact
// rational lattice-path counts and mpmath (tests/fixtures/uq_oracle.json, made by
// tests/fixtures/make_uq_oracle.py), scipy.stats.ks_2samp and the n = m closed form.
#include "compute/uq/ks2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

const nlohmann::json& oracle() {
  static const nlohmann::json j =
      test::load_json(test::source_dir() / "tests/fixtures/uq_oracle.json");
  return j;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

TEST(Ks2, SpecTable34) {
  // Spec 3.4 [computed]: exact p (8 digits; the fixture's exact rationals below check 1e-10),
  // plain asymptotic Q(sqrt(n_e) D) and Stephens-corrected (6 digits: within 1e-6).
  struct Row {
    int n, m;
    double d, exact, asym, stephens;
  };
  const Row rows[] = {{5, 8, 3.0 / 4, 0.04195804, 0.062761, 0.029391},
                      {5, 8, 27.0 / 40, 0.07925408, 0.121126, 0.065530},
                      {10, 10, 0.6, 0.05244755, 0.054646, 0.031047},
                      {10, 10, 0.5, 0.16782134, 0.164079, 0.110840},
                      {15, 28, 0.5, 0.00900442, 0.015138, 0.009208},
                      {50, 50, 0.27, 0.03919459, 0.052242, 0.042348},
                      {100, 100, 0.2, 0.03638429, 0.036631, 0.031377},
                      {100, 80, 0.2, 0.04985661, 0.057130, 0.049316},
                      {200, 300, 0.125, 0.04424833, 0.047035, 0.043006}};
  double worst_a = 0;
  for (const Row& r : rows) {
    EXPECT_NEAR(ks2_pvalue_exact(r.n, r.m, r.d), r.exact, 5e-9) << r.n << "/" << r.m << " " << r.d;
    const double a = ks2_pvalue_asymptotic(r.n, r.m, r.d, false);
    const double s = ks2_pvalue_asymptotic(r.n, r.m, r.d, true);
    worst_a = std::max({worst_a, std::fabs(a - r.asym), std::fabs(s - r.stephens)});
    EXPECT_NEAR(a, r.asym, 1e-6) << r.n << "/" << r.m;
    EXPECT_NEAR(s, r.stephens, 1e-6) << r.n << "/" << r.m;
    // The automatic choice is exact at these sizes.
    const Ks2Result k = ks2_pvalue(r.n, r.m, r.d);
    EXPECT_EQ(k.method, Ks2Method::Exact);
    EXPECT_EQ(k.p, ks2_pvalue_exact(r.n, r.m, r.d));
  }
  std::printf("ks2 asymptotic vs spec table: worst %.3g\n", worst_a);
}

TEST(Ks2, ExactMatchesRationalCounts) {
  // Python-integer path counts, p = 1 - inside / C(n+m, n) as a Fraction: 1e-10 relative
  // (spec 3.4) down to p = 4e-40 (n = m = 1000, D = 0.3: the first-exit sum keeps small p
  // accurate where 1 - P(inside) would give 0).
  double worst = 0;
  for (const auto& c : oracle()["ks_exact"]) {
    const int n = c["n"], m = c["m"];
    const double d = c["d_num"].get<double>() / c["d_den"].get<double>();
    const double want = c["p"];
    const double got = ks2_pvalue_exact(n, m, d);
    worst = std::max(worst, rel(got, want));
    EXPECT_LE(rel(got, want), 1e-10)
        << n << "/" << m << " d " << d << " got " << got << " want " << want;
  }
  std::printf("ks2 exact vs rational counts: worst relative error %.3g\n", worst);
}

TEST(Ks2, EqualSizesClosedForm) {
  // n = m: P(D >= h/n) = 2 sum_{k>=1} (-1)^(k-1) C(2n, n - k h) / C(2n, n) (spec 2.5.4;
  // Gnedenko and Korolyuk 1951), each ratio by lgamma: 1e-11 relative.
  for (const int n : {5, 10, 37, 100, 400}) {
    for (const int h : {2, 3, n / 4 + 1, n / 2, n}) {
      if (h < 1 || h > n) continue;
      double s = 0;
      for (int k = 1; n - k * h >= 0; ++k) {
        const double lr =
            std::lgamma(n + 1.0) * 2 - std::lgamma(n - k * h + 1.0) - std::lgamma(n + k * h + 1.0);
        s += (k % 2 ? 2 : -2) * std::exp(lr);
      }
      EXPECT_LE(rel(ks2_pvalue_exact(n, n, double(h) / n), s), 1e-11) << n << " " << h;
    }
  }
  // The 10/10 row of the table: 2 C(20, 4) / C(20, 10) = 9690 / 184756.
  EXPECT_LE(rel(ks2_pvalue_exact(10, 10, 0.6), 2.0 * 4845 / 184756), 1e-13);
}

TEST(Ks2, KolmogorovQ) {
  // Spec 3.4 [computed] to 8 decimals, and 40-digit mpmath: 1e-14 absolute.
  EXPECT_NEAR(kolmogorov_q(0.5), 0.96394524, 5e-9);
  EXPECT_NEAR(kolmogorov_q(0.8), 0.54414241, 5e-9);
  EXPECT_NEAR(kolmogorov_q(1.0), 0.26999967, 5e-9);
  EXPECT_NEAR(kolmogorov_q(1.2239), 0.09997449, 5e-9);
  EXPECT_NEAR(kolmogorov_q(1.3581), 0.04999963, 5e-9);
  EXPECT_NEAR(kolmogorov_q(1.5), 0.02221796, 5e-9);
  EXPECT_NEAR(kolmogorov_q(1.628), 0.00997552, 5e-9);
  EXPECT_NEAR(kolmogorov_q(2.0), 0.00067093, 5e-9);
  for (const auto& c : oracle()["ks_q"]) {
    EXPECT_NEAR(kolmogorov_q(c["lambda"]), c["q"].get<double>(), 1e-14) << c["lambda"];
  }
  EXPECT_EQ(kolmogorov_q(0.0), 1.0);
  EXPECT_EQ(kolmogorov_q(-1.0), 1.0);
}

TEST(Ks2, CriticalValues) {
  // Spec 2.5.3: c(alpha) to 4 decimals.
  const double alpha[] = {0.20, 0.10, 0.05, 0.025, 0.01, 0.005, 0.001};
  const double c[] = {1.0730, 1.2239, 1.3581, 1.4802, 1.6276, 1.7308, 1.9495};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(ks_c_alpha(alpha[i]), c[i], 5e-5) << alpha[i];
  // Spec 2.5 paper scale: n = 9000, m = 1000 -> D_crit(0.05) = 0.0453, D_crit(0.01) = 0.0543.
  EXPECT_NEAR(ks2_critical_value(9000, 1000, 0.05), 0.0453, 5e-5);
  EXPECT_NEAR(ks2_critical_value(9000, 1000, 0.01), 0.0543, 5e-5);
  // Spec 3.4: the published table's 1.63 sqrt(43/420) = 0.522 for 15/28 at 0.01 (1.63 is c
  // rounded: 0.0024 x 0.32 = 8e-4 of slack).
  EXPECT_NEAR(ks2_critical_value(15, 28, 0.01), 0.522, 1.5e-3);
  // Spec 3.4: the table's exact critical D for n = 5, m = 8 at 0.05 is 30/40: p(30/40) <= 0.05
  // and the next lattice value below, 27/40 (multiples of 1/40), has p > 0.05.
  EXPECT_LE(ks2_pvalue_exact(5, 8, 30.0 / 40), 0.05);
  EXPECT_GT(ks2_pvalue_exact(5, 8, 27.0 / 40), 0.05);
}

TEST(Ks2, TiesAndStatistic) {
  // a = {1, 2, 2, 3}, b = {2, 2, 2, 4}: at t = 1, 1/4; at t = 2 both samples move past all
  // 2s: |3/4 - 3/4| = 0; t = 3: 1/4; D = 1/4. Stepping through a's 2s first would give 3/4.
  EXPECT_DOUBLE_EQ(ks2_statistic({1, 2, 2, 3}, {2, 2, 2, 4}), 0.25);
  EXPECT_DOUBLE_EQ(ks2_statistic({1, 2, 3}, {4, 5}), 1.0);
  EXPECT_DOUBLE_EQ(ks2_statistic({1, 2, 3}, {3, 2, 1}), 0.0);
  EXPECT_THROW(ks2_statistic({}, {1.0}), std::invalid_argument);
  EXPECT_THROW(ks2_statistic({1.0, NAN}, {1.0}), std::invalid_argument);
  // p(D = 1) for 3/4 is 2 / C(7, 3) = 2/35.
  EXPECT_LE(rel(ks2_pvalue_exact(3, 4, 1.0), 2.0 / 35), 1e-13);
  EXPECT_EQ(ks2_pvalue_exact(3, 4, 0.0), 1.0);
}

TEST(Ks2, MatchesScipyKs2samp) {
  // scipy.stats.ks_2samp(method="exact"): D to 1e-15 (both are ratios of integers), p to 1e-10
  // relative; two of the samples are rounded to a grid and hold many ties.
  double worst = 0;
  for (const auto& c : oracle()["ks_2samp"]) {
    const std::vector<double> a = c["a"], b = c["b"];
    const Ks2Result r = ks2_test(a, b, Ks2Method::Exact);
    EXPECT_NEAR(r.d, c["d"].get<double>(), 1e-15);
    worst = std::max(worst, rel(r.p, c["p"]));
    EXPECT_LE(rel(r.p, c["p"]), 1e-10) << a.size() << "/" << b.size();
  }
  std::printf("ks2 vs scipy ks_2samp exact: worst relative p error %.3g\n", worst);
}

TEST(Ks2, AutomaticChoiceAndHolm) {
  EXPECT_EQ(ks2_pvalue(1000, 1000, 0.05).method, Ks2Method::Exact);
  const Ks2Result big = ks2_pvalue(1000, 1001, 0.05);
  EXPECT_EQ(big.method, Ks2Method::Stephens);
  EXPECT_EQ(big.p, ks2_pvalue_asymptotic(1000, 1001, 0.05, true));
  // At n = m = 1000 exact and Stephens agree to a few % (spec 3.4: within a few % for n_e >= 40).
  EXPECT_NEAR(ks2_pvalue(1000, 1000, 0.06).p, ks2_pvalue_asymptotic(1000, 1000, 0.06, true),
              0.1 * ks2_pvalue(1000, 1000, 0.06).p);
  // Holm (1979) by hand: sorted p 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06,
  // 0.04 -> running max 0.02, 0.03, 0.06, 0.06, reported in the input order.
  const std::vector<double> adj = holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-16);
  EXPECT_NEAR(adj[1], 0.06, 1e-16);
  EXPECT_NEAR(adj[2], 0.06, 1e-16);
  EXPECT_NEAR(adj[3], 0.02, 1e-16);
  EXPECT_EQ(holm_adjust({0.5, 0.9})[1], 1.0);  // capped at 1
  EXPECT_TRUE(holm_adjust({}).empty());
}

}  // namespace
}  // namespace apsis::compute
