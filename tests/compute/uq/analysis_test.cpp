// Tests of compute/uq/analysis.h on a toy model whose indices are known in closed form: the
// Sobol study indices leave out exactly the base rows with a failed run (and then find the
// analytic indices that the failed runs' outputs would otherwise swamp), and the analysis of a
// degenerate sample (10 runs, a predicate never met, a constant output, a requirement never
// met) runs to the end with finite numbers in its JSON.
#include "compute/uq/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace apsis::compute {
namespace {

// y0 = x0 + 2 x1 on U(0,1)^3: V = 5/12, S = ST = (1/5, 4/5, 0). y1 = 5 (constant). A run with
// x2 > 0.95 "fails" (status 3) and reports y0 = -1000, the way a MAV run that hits the ground
// reports an orbit hundreds of km low.
UqModel toy() {
  UqModel m;
  m.name = "toy";
  m.inputs = {{"x0", "", ""}, {"x1", "", ""}, {"x2", "", ""}};
  m.outputs = {{"y0", "km", ""}, {"y1", "kg", ""}};
  m.evaluate = [](const double* x, double* y) {
    const bool failed = x[2] > 0.95;
    y[0] = failed ? -1000.0 : x[0] + 2 * x[1];
    y[1] = 5.0;
    return failed ? 3 : 0;
  };
  return m;
}

std::vector<Distribution> unit_cube() {
  return {Distribution::uniform(0, 1), Distribution::uniform(0, 1), Distribution::uniform(0, 1)};
}

TEST(UqAnalysis, SobolLeavesOutTheBaseRowsWithAFailedRun) {
  const UqModel m = toy();
  const int n = 4000;
  const SobolSample s = run_sobol_sample(m, unit_cube(), n, 7);
  ASSERT_EQ(s.table.x.rows(), n * 5);
  // The rows left out, by brute force over the five blocks [A; B; AB_0; AB_1; AB_2]: a base row
  // is out when x2 > 0.95 in A or in B (AB_2 carries B's x2, the others A's).
  std::vector<int> expected;
  for (int j = 0; j < n; ++j) {
    if (s.table.x(j, 2) > 0.95 || s.table.x(n + j, 2) > 0.95) expected.push_back(j);
  }
  ASSERT_GT(expected.size(), 300u);  // ~ 1 - 0.95^2 of 4000 = 390
  EXPECT_EQ(sobol_failed_base_rows(s), expected);
  const std::vector<SobolIndices> idx = sobol_study_indices(s, 0, 7);
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0].n, n - static_cast<int>(expected.size()));
  // The analytic indices, within the estimator's noise at N ~ 3600 (sd ~ 0.01-0.02). With a
  // failed run's -1000 km kept, S_T(x2) would be ~1 and the others ~0.
  EXPECT_NEAR(idx[0].S[0], 0.2, 0.06);
  EXPECT_NEAR(idx[0].S[1], 0.8, 0.06);
  EXPECT_NEAR(idx[0].S[2], 0.0, 0.03);
  EXPECT_NEAR(idx[0].ST[0], 0.2, 0.03);
  EXPECT_NEAR(idx[0].ST[1], 0.8, 0.06);
  EXPECT_NEAR(idx[0].ST[2], 0.0, 1e-12);  // y0 does not depend on x2: fA = fAB_2 on kept rows
  EXPECT_NEAR(idx[0].variance, 5.0 / 12.0, 0.03);
  EXPECT_TRUE(idx[1].constant);
  // The JSON lists them and the base size used.
  const nlohmann::json j = sobol_json(m, s, idx);
  EXPECT_EQ(j["design"]["excluded_base_rows"].size(), expected.size());
  EXPECT_EQ(j["design"]["N_used"], n - static_cast<int>(expected.size()));
}

// The CDF band of an output whose failed runs lie far out (5 % of y0 at -1000 against a bulk
// in [0, 3]): on 200 points spaced over min..max only one fell in the bulk, and the band's
// half-width quoted at the median was read at another F (the 1-sigma band looked 13 % narrower
// than sqrt(F(1-F)/n) on the MAV report). On 200 order statistics the grid steps by ~n/200
// runs, and at every point the bootstrap sd is the binomial sqrt(F(1-F)/n) of spec 2.4
// (R = 1000: relative sd of the estimate 2.2 %, so 10 % is a 4.5-sigma bound).
TEST(UqAnalysis, CdfBandIsTheBinomialSdEverywhere) {
  const UqModel m = toy();
  const int n = 2000;
  const SampleTable t = run_lhs_sample(m, unit_cube(), n, 5, false);
  UqAnalysisSettings st;
  st.outputs = {0};
  st.pce = false;
  st.bootstrap = 1000;
  const UqAnalysis a = analyse_sample(m, unit_cube(), t, st);
  ASSERT_EQ(a.outputs.size(), 1u);
  const BootstrapResult& b = a.outputs[0].bootstrap;
  ASSERT_GE(b.cdf.at.size(), 150u);
  double gap = 0, worst = 0;
  for (size_t g = 0; g < b.cdf.at.size(); ++g) {
    if (g > 0) gap = std::max(gap, b.cdf.estimate[g] - b.cdf.estimate[g - 1]);
    const double f = b.cdf.estimate[g];
    if (f < 0.05 || f > 0.95) continue;
    const double binomial = std::sqrt(f * (1 - f) / n);
    worst = std::max(worst, std::abs(b.cdf.sd[g] / binomial - 1));
    EXPECT_NEAR(b.cdf.sd[g], binomial, 0.10 * binomial) << "F = " << f;
  }
  std::printf("CDF band: largest F step between grid points %.4f, worst |sd / binomial - 1| %.3f\n",
              gap, worst);
  EXPECT_LE(gap,
            0.006);  // about 10 runs of 2,000 a step (the failed runs are one point at F = 0.05)
  const BandAtMedian med = band_at_median(b);
  ASSERT_TRUE(med.found);
  EXPECT_NEAR(med.f, 0.5, 0.006);
  EXPECT_NEAR(med.binomial_sd, std::sqrt(med.f * (1 - med.f) / n), 1e-15);
  EXPECT_NEAR(med.sd, med.binomial_sd, 0.10 * med.binomial_sd);
}

TEST(UqAnalysis, SobolDesignWhoseBaseRowsAllFailedIsAnError) {
  UqModel m = toy();
  m.evaluate = [](const double*, double* y) {
    y[0] = y[1] = 0;
    return 3;
  };
  const SobolSample s = run_sobol_sample(m, unit_cube(), 16, 1);
  EXPECT_EQ(sobol_failed_base_rows(s).size(), 16u);
  EXPECT_THROW(sobol_study_indices(s, 10, 1), std::invalid_argument);
}

TEST(UqAnalysis, DegenerateSampleRunsToTheEnd) {
  const UqModel m = toy();
  const std::vector<Distribution> in = unit_cube();
  const SampleTable t = run_lhs_sample(m, in, 10, 3, false);
  UqAnalysisSettings st;
  st.outputs = {0, 1};
  st.bootstrap = 50;
  UqPredicate never;
  never.name = "never";
  never.conditions = {{0, 100, 101}};
  st.predicates = {never};
  UqRequirement req;
  req.name = "never met";
  req.input = 0;
  req.output = 1;  // the constant output: its tails (5) are never in [100, 101]. On y0 a 10-run
                   // sample's 2-bin lines through the failed run's -1000 extrapolate into the band.
  req.min = 100;
  req.max = 101;
  st.requirements = {req};
  const UqAnalysis a = analyse_sample(m, in, t, st);
  EXPECT_EQ(a.runs, 10);
  ASSERT_EQ(a.predicates.size(), 1u);
  EXPECT_FALSE(a.predicates[0].filtering.computable);
  EXPECT_FALSE(a.tree.has_value());
  EXPECT_FALSE(a.pce.has_value());  // 20 terms need >= 40 nominal runs
  ASSERT_EQ(a.requirements.size(), 1u);
  EXPECT_EQ(a.requirements[0].solve.chosen().status, RequirementStatus::NotMetAtNominal);
  // The constant output: sd 0, every percentile 5, a band of zero width.
  EXPECT_EQ(a.outputs[1].summary.sd, 0.0);
  for (double q : a.outputs[1].summary.q) EXPECT_EQ(q, 5.0);
  // No NaN anywhere (nlohmann writes a NaN as null).
  const std::string js = analysis_json(m, in, a, st).dump();
  EXPECT_EQ(js.find("null"), std::string::npos) << js;
}

}  // namespace
}  // namespace apsis::compute
