// Tests of compute/uq/sobol.h against closed-form indices (compute/uq/test_functions.h, itself
// checked against the spec's tables) with plain Monte Carlo A and B. Tolerances follow spec
// uq-mav.md 3.1: N = 8192 with atol 0.05 (>= 3.5 sd of every estimate).
#include "compute/uq/sobol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "compute/uq/test_functions.h"
#include "tests/compute/uq/mc_design.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The pick-freeze design of model inputs x = lo + (hi - lo) u from two independent uniform
// streams of `seed`.
Eigen::MatrixXd uniform_pick_freeze(int n, int k, uint64_t seed, double lo, double hi) {
  const Eigen::MatrixXd A = test_uq::mc_uniform(n, k, seed, 0);
  const Eigen::MatrixXd B = test_uq::mc_uniform(n, k, seed, 1);
  const Eigen::MatrixXd X = pick_freeze_design(A, B);
  return (X.array() * (hi - lo) + lo).matrix();
}

void expect_close(const SobolIndices& r, const ExactIndices& e, double atol, const char* what) {
  ASSERT_EQ(r.S.size(), static_cast<Eigen::Index>(e.S.size()));
  double worst = 0, worst_sd = 0;
  for (Eigen::Index i = 0; i < r.S.size(); ++i) {
    worst = std::max({worst, std::fabs(r.S[i] - e.S[i]), std::fabs(r.ST[i] - e.ST[i])});
    worst_sd = std::max({worst_sd, r.S_sd[i], r.ST_sd[i]});
  }
  std::printf("%s: worst |error| %.4f (atol %.3f), largest bootstrap sd %.4f\n", what, worst, atol,
              worst_sd);
  for (Eigen::Index i = 0; i < r.S.size(); ++i) {
    EXPECT_NEAR(r.S[i], e.S[i], atol) << what << " S" << i + 1;
    EXPECT_NEAR(r.ST[i], e.ST[i], atol) << what << " ST" << i + 1;
    // The bootstrap sd must account for the error: within 4 sd (or a 1e-3 floor for indices
    // whose sd is tiny).
    EXPECT_LE(std::fabs(r.S[i] - e.S[i]), 4 * r.S_sd[i] + 1e-3) << what << " S" << i + 1;
    EXPECT_LE(std::fabs(r.ST[i] - e.ST[i]), 4 * r.ST_sd[i] + 1e-3) << what << " ST" << i + 1;
    EXPECT_NE(r.check[i], SobolCheck::negative_beyond_noise) << what << i + 1;
    EXPECT_NE(r.check[i], SobolCheck::above_total_beyond_noise) << what << i + 1;
  }
}

TEST(Sobol, PickFreezeLayout) {
  Eigen::MatrixXd A(2, 3), B(2, 3);
  A << 1, 2, 3, 4, 5, 6;
  B << 10, 20, 30, 40, 50, 60;
  const Eigen::MatrixXd X = pick_freeze_design(A, B);
  Eigen::MatrixXd expected(10, 3);
  expected << 1, 2, 3, 4, 5, 6,  // A
      10, 20, 30, 40, 50, 60,    // B
      10, 2, 3, 40, 5, 6,        // AB_1: column 1 from B
      1, 20, 3, 4, 50, 6,        // AB_2
      1, 2, 30, 4, 5, 60;        // AB_3
  EXPECT_EQ(X, expected);
  EXPECT_THROW(pick_freeze_design(A, B.leftCols(2)), std::invalid_argument);
  EXPECT_THROW(sobol_indices_single(Eigen::VectorXd::Zero(11), 3), std::invalid_argument);
}

TEST(Sobol, IshigamiN8192) {
  const int n = 8192;
  const Eigen::MatrixXd X = uniform_pick_freeze(n, 3, 2024, -kPi, kPi);
  const SobolIndices r =
      sobol_indices_single(Eigen::VectorXd(test_uq::evaluate(ishigami_model(), X)), 3);
  const ExactIndices e = ishigami_indices();
  expect_close(r, e, 0.05, "ishigami");
  EXPECT_EQ(r.n, n);
  // V and mean: 2N = 16384 draws, se(mean) = sqrt(V/2N) = 0.029, se(V) ~ 0.1; 5 se.
  EXPECT_NEAR(r.mean, e.mean, 0.15);
  EXPECT_NEAR(r.variance, e.variance, 0.5);
  EXPECT_NEAR(r.sum_S, 0.3139052 + 0.4424111, 0.1);
  // The percentile interval is about +-1.96 sd (the estimators are close to normal at this N).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.S_hi[i] - r.S_lo[i], 2 * r.S_conf[i], 0.25 * r.S_conf[i]) << i;
    EXPECT_NEAR(r.ST_hi[i] - r.ST_lo[i], 2 * r.ST_conf[i], 0.25 * r.ST_conf[i]) << i;
    EXPECT_LE(r.S_lo[i], r.S[i]);
    EXPECT_GE(r.S_hi[i], r.S[i]);
  }
}

TEST(Sobol, SobolGSalibDefault) {
  const std::vector<double> a = sobol_g_salib_default_a();
  const Eigen::MatrixXd X = uniform_pick_freeze(8192, 8, 7, 0, 1);
  const SobolIndices r =
      sobol_indices_single(Eigen::VectorXd(test_uq::evaluate(sobol_g_model(a), X)), 8);
  expect_close(r, sobol_g_indices(a), 0.05, "G");
}

TEST(Sobol, LinearAdditive) {
  const Eigen::MatrixXd X = uniform_pick_freeze(8192, 3, 99, 0, 1);
  const SobolIndices r =
      sobol_indices_single(Eigen::VectorXd(test_uq::evaluate(linear_model({1, 2, 3}), X)), 3);
  expect_close(r, linear_indices({1, 2, 3}, {1, 1, 1}, {0, 0, 0}), 0.05, "linear");
  // Additive: sum S ~ sum ST ~ 1.
  EXPECT_NEAR(r.sum_S, 1, 0.1);
  EXPECT_NEAR(r.sum_ST, 1, 0.1);
}

TEST(Sobol, NonZeroMeanProductNeedsCentring) {
  // x1 ~ N(1, 1), x2 ~ N(2, 1) (spec 3.3). Shifting the output by 1000 (mean/sd ~ 400) must
  // change nothing because every output is centred by the pooled mean; the uncentred
  // estimator mean(fB (fAB - fA)) / V, computed here on the same runs, is ruined by it.
  const int n = 8192;
  Eigen::MatrixXd A = test_uq::mc_normal(n, 2, 5, 0), B = test_uq::mc_normal(n, 2, 5, 1);
  for (Eigen::MatrixXd* m : {&A, &B}) {
    m->col(0).array() += 1;
    m->col(1).array() += 2;
  }
  const Eigen::VectorXd y = test_uq::evaluate(product_model(), pick_freeze_design(A, B)).col(0);
  const SobolIndices r = sobol_indices_single(y, 2);
  const ExactIndices e = product_indices(1, 1, 2, 1);
  expect_close(r, e, 0.05, "product");
  EXPECT_NEAR(r.mean, 2, 0.1);

  const Eigen::VectorXd shifted = (y.array() + 1000).matrix();
  const SobolIndices s = sobol_indices_single(shifted, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.S[i], r.S[i], 1e-9) << i;
    EXPECT_NEAR(s.ST[i], r.ST[i], 1e-9) << i;
    EXPECT_NEAR(s.S_sd[i], r.S_sd[i], 1e-9) << i;
  }
  const Eigen::ArrayXd fa = shifted.head(n), fb = shifted.segment(n, n),
                       fab1 = shifted.segment(2 * n, n);
  const double uncentred_s1 = (fb * (fab1 - fa)).mean() / r.variance;
  EXPECT_GT(std::fabs(uncentred_s1 - e.S[0]), 0.5) << "the uncentred estimator should fail here";
}

TEST(Sobol, ConstantOutputGivesZeros) {
  // SALib test_constant_output: all indices 0 and CI 0; 0.1 is not exact in binary, so the
  // pooled mean is not exactly the value and the guard must still hold.
  for (double c : {3.5, 0.1}) {
    const SobolIndices r = sobol_indices_single(Eigen::VectorXd::Constant(5 * 64, c), 3);
    EXPECT_TRUE(r.constant);
    EXPECT_EQ(r.variance, 0);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(r.S[i], 0);
      EXPECT_EQ(r.ST[i], 0);
      EXPECT_EQ(r.S_lo[i], 0);
      EXPECT_EQ(r.S_hi[i], 0);
      EXPECT_EQ(r.ST_hi[i], 0);
      EXPECT_EQ(r.S_sd[i], 0);
      EXPECT_EQ(r.check[i], SobolCheck::ok);
    }
  }
}

TEST(Sobol, OutputsShareTheBootstrapDraws) {
  // An affine transform of an output leaves every index unchanged; with shared resamples the
  // bootstrap sd and intervals of both columns agree too (to round-off).
  const Eigen::MatrixXd X = uniform_pick_freeze(512, 3, 3, -kPi, kPi);
  Eigen::MatrixXd y(X.rows(), 2);
  y.col(0) = test_uq::evaluate(ishigami_model(), X).col(0);
  y.col(1) = (y.col(0).array() * -2.5 + 7).matrix();
  const std::vector<SobolIndices> r = sobol_indices(y, 3, {200, 17});
  ASSERT_EQ(r.size(), 2u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r[1].S[i], r[0].S[i], 1e-12);
    EXPECT_NEAR(r[1].S_sd[i], r[0].S_sd[i], 1e-12);
    EXPECT_NEAR(r[1].ST_lo[i], r[0].ST_lo[i], 1e-12);
    EXPECT_NEAR(r[1].S_hi[i], r[0].S_hi[i], 1e-12);
    EXPECT_GT(r[0].S_sd[i], 0);
  }
  EXPECT_NEAR(r[1].variance, 6.25 * r[0].variance, 1e-9 * r[0].variance);
}

// Ishigami at N = 64 (the report's small-study case): the bootstrap intervals of the large
// indices are wider than 0.2 and some reach past [0, 1]; every such index is flagged, and the
// digits quoted follow the interval (one decimal at +-0.1 or more). At N = 8192 nothing is wide.
TEST(Sobol, SmallDesignIsFlaggedAndQuotedToItsInterval) {
  const SobolIndices r =
      sobol_indices_single(Eigen::VectorXd(test_uq::evaluate(
                               ishigami_model(), uniform_pick_freeze(64, 3, 5, -kPi, kPi))),
                           3, {500, 9});
  const std::vector<SobolWarning> w = sobol_warnings(r);
  int wide = 0, outside = 0;
  for (const SobolWarning& x : w) {
    wide += x.kind == "wide_interval";
    outside += x.kind == "interval_outside_unit";
    std::printf("N = 64: %s%d %s\n", x.index.c_str(), x.input + 1, x.kind.c_str());
  }
  EXPECT_GE(wide, 2);
  for (int i = 0; i < 3; ++i) {
    for (const auto& [lo, hi, name] :
         {std::tuple{r.S_lo[i], r.S_hi[i], "S"}, std::tuple{r.ST_lo[i], r.ST_hi[i], "ST"}}) {
      const bool flagged_wide =
          std::any_of(w.begin(), w.end(), [&, nm = std::string(name)](const SobolWarning& x) {
            return x.input == i && x.index == nm && x.kind == "wide_interval";
          });
      EXPECT_EQ(flagged_wide, hi - lo > 0.2) << name << i + 1;
      const bool flagged_out =
          std::any_of(w.begin(), w.end(), [&, nm = std::string(name)](const SobolWarning& x) {
            return x.input == i && x.index == nm && x.kind == "interval_outside_unit";
          });
      EXPECT_EQ(flagged_out, lo < 0 || hi > 1) << name << i + 1;
      if (hi - lo > 0.2) {
        EXPECT_EQ(sobol_decimals(lo, hi), 1) << name << i + 1;
      }
    }
  }
  (void)outside;
  // The digit rule on its own: half-widths 0.15, 0.04, 0.004, 0 (no bootstrap).
  EXPECT_EQ(sobol_decimals(0.35, 0.65), 1);
  EXPECT_EQ(sobol_decimals(0.46, 0.54), 2);
  EXPECT_EQ(sobol_decimals(0.496, 0.504), 3);
  EXPECT_EQ(sobol_decimals(0.5, 0.5), 3);
  // S above S_T beyond noise is flagged as such.
  SobolIndices fake = r;
  fake.check[0] = SobolCheck::above_total_beyond_noise;
  const std::vector<SobolWarning> w2 = sobol_warnings(fake);
  EXPECT_TRUE(std::any_of(w2.begin(), w2.end(), [](const SobolWarning& x) {
    return x.input == 0 && x.kind == "above_total_beyond_noise";
  }));
  // A large design: narrow intervals, no wide flag; the sums' intervals bracket the sums.
  const SobolIndices big =
      sobol_indices_single(Eigen::VectorXd(test_uq::evaluate(
                               ishigami_model(), uniform_pick_freeze(8192, 3, 6, -kPi, kPi))),
                           3, {200, 9});
  for (const SobolWarning& x : sobol_warnings(big))
    EXPECT_NE(x.kind, "wide_interval") << x.index << x.input + 1;
  EXPECT_LE(big.sum_ST_lo, big.sum_ST);
  EXPECT_GE(big.sum_ST_hi, big.sum_ST);
  EXPECT_EQ(big.ST_boot.rows(), 200);
}

TEST(Sobol, BootstrapSdMatchesSpreadOverSeeds) {
  // 200 independent Ishigami designs at N = 1024 (R = 300 resamples each): the sd of each
  // estimate over the seeds against the mean bootstrap sd, within a factor 1.2. For a normal
  // estimator the sd of 200 values has a relative standard error of 5 %; ST3 (x3^4 enters
  // squared) is heavy-tailed and its spread converges more slowly: with 20 seeds its ratio was
  // 1.55, with 200 seeds 1.04. Measured ratios at 200 seeds: 0.975-1.065.
  const int seeds = 200, n = 1024;
  Eigen::MatrixXd S(seeds, 3), ST(seeds, 3), boot_S(seeds, 3), boot_ST(seeds, 3);
  for (int s = 0; s < seeds; ++s) {
    const Eigen::MatrixXd X = uniform_pick_freeze(n, 3, 1000 + s, -kPi, kPi);
    const SobolIndices r = sobol_indices_single(
        Eigen::VectorXd(test_uq::evaluate(ishigami_model(), X)), 3, {300, 77u + s});
    S.row(s) = r.S.transpose();
    ST.row(s) = r.ST.transpose();
    boot_S.row(s) = r.S_sd.transpose();
    boot_ST.row(s) = r.ST_sd.transpose();
  }
  auto spread = [](const Eigen::VectorXd& v) {
    return std::sqrt((v.array() - v.mean()).square().sum() / (v.size() - 1));
  };
  for (int i = 0; i < 3; ++i) {
    for (const auto& [est, boot, name] :
         {std::tuple{&S, &boot_S, "S"}, std::tuple{&ST, &boot_ST, "ST"}}) {
      const double over_seeds = spread(est->col(i));
      const double bootstrap = boot->col(i).mean();
      EXPECT_LT(bootstrap / over_seeds, 1.2) << name << i + 1;
      EXPECT_GT(bootstrap / over_seeds, 1 / 1.2) << name << i + 1;
      std::printf("%s%d: sd over seeds %.4f, mean bootstrap sd %.4f, ratio %.3f\n", name, i + 1,
                  over_seeds, bootstrap, bootstrap / over_seeds);
    }
  }
}

}  // namespace
}  // namespace apsis::compute
