// Tests of compute/uq/test_functions.h: the closed forms against the spec's printed tables
// (uq-mav.md 3.1-3.3, computed independently for the spec), and each model's output against its
// own closed-form mean and variance by plain Monte Carlo.
#include "compute/uq/test_functions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/compute/uq/mc_design.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expect_indices(const ExactIndices& e, double v, const std::vector<double>& s,
                    const std::vector<double>& st, double tol) {
  EXPECT_NEAR(e.variance, v, tol * std::max(1.0, v));
  ASSERT_EQ(e.S.size(), s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(e.S[i], s[i], tol) << "S" << i + 1;
    EXPECT_NEAR(e.ST[i], st[i], tol) << "ST" << i + 1;
  }
}

TEST(UqTestFunctions, IshigamiClosedFormsMatchSpecTable) {
  // Spec 3.1 table: the (7, 0.1) row has 7 decimals (tolerance 1e-7), the others 6 (1e-6).
  const ExactIndices a = ishigami_indices(7, 0.1);
  expect_indices(a, 13.8445879, {0.3139052, 0.4424111, 0}, {0.5575889, 0.4424111, 0.2436837}, 1e-7);
  EXPECT_DOUBLE_EQ(a.mean, 3.5);
  expect_indices(ishigami_indices(7, 0.05), 8.916942, {0.218519, 0.686895, 0},
                 {0.313105, 0.686895, 0.094587}, 1e-6);
  expect_indices(ishigami_indices(5, 0.1), 10.844588, {0.400743, 0.288162, 0},
                 {0.711838, 0.288162, 0.311095}, 1e-6);
}

TEST(UqTestFunctions, SobolGClosedFormsMatchSpecTable) {
  // Spec 3.2, 6 decimals on S and ST (tolerance 1e-6), 8 on V (1e-8).
  const ExactIndices d = sobol_g_indices(sobol_g_salib_default_a());
  EXPECT_NEAR(d.variance, 0.46542443, 1e-8);
  const std::vector<double> s = {0.716192, 0.179048, 0.023676, 0.007162, 0.000072};
  const std::vector<double> st = {0.787144, 0.242198, 0.034317, 0.010460, 0.000105};
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(d.S[i], s[std::min<size_t>(i, 4)], 1e-6) << i;
    EXPECT_NEAR(d.ST[i], st[std::min<size_t>(i, 4)], 1e-6) << i;
  }
  const ExactIndices t = sobol_g_indices({78, 12, 0.5, 2, 97, 33});
  EXPECT_NEAR(t.variance, 0.19346979, 1e-8);
  expect_indices(t, t.variance, {0.000276, 0.010195, 0.765743, 0.191436, 0.000179, 0.001490},
                 {0.000329, 0.012143, 0.795970, 0.220313, 0.000214, 0.001778}, 1e-6);
  const ExactIndices u = sobol_g_indices({0, 0.5, 3, 9, 99, 99});
  EXPECT_NEAR(u.variance, 0.56807093, 1e-8);
  expect_indices(u, u.variance, {0.586781, 0.260792, 0.036674, 0.005868, 0.000059, 0.000059},
                 {0.690086, 0.356173, 0.056334, 0.009171, 0.000092, 0.000092}, 1e-6);
}

TEST(UqTestFunctions, LinearProductAndPceOracleMatchSpec) {
  // Spec 3.3, 6 decimals.
  const ExactIndices lin = linear_indices({1, 2, 3}, {1, 1, 1}, {0, 0, 0});
  expect_indices(lin, 14, {0.071429, 0.285714, 0.642857}, {0.071429, 0.285714, 0.642857}, 1e-6);
  const ExactIndices p = product_indices(1, 1, 2, 1);
  expect_indices(p, 6, {0.666667, 0.166667}, {0.833333, 0.333333}, 1e-6);
  EXPECT_DOUBLE_EQ(p.mean, 2);
  const ExactIndices o = pce_oracle_indices();
  expect_indices(o, 0.533333, {0.625, 0.166667, 0}, {0.833333, 0.166667, 0.208333}, 1e-6);
  EXPECT_NEAR(o.mean, 1.0 / 3, 1e-15);
}

TEST(UqTestFunctions, ModelsEvaluateTheirFormulas) {
  // Hand values: Ishigami(pi/2, pi/2, 1) = 1 + 7 + 0.1; G with a_1 = 0 vanishes at x_1 = 1/2;
  // G at x = 0 is prod (2 + a_i)/(1 + a_i).
  double y = 0;
  const double xi[3] = {kPi / 2, kPi / 2, 1};
  ishigami_model().evaluate(xi, &y);
  EXPECT_NEAR(y, 8.1, 1e-14);
  const double xg[2] = {0.5, 0.9};
  sobol_g_model({0, 1}).evaluate(xg, &y);
  EXPECT_EQ(y, 0);
  const double x0[2] = {0, 0};
  sobol_g_model({0, 1}).evaluate(x0, &y);
  EXPECT_NEAR(y, 2.0 * 1.5, 1e-15);
  const double xo[3] = {0.5, -0.5, 2};
  pce_oracle_model().evaluate(xo, &y);
  EXPECT_NEAR(y, 0.5 + 0.25 + 1.0, 1e-15);
}

// Mean and variance of the model's output over 400,000 Monte Carlo points against the closed
// form, within 5 standard errors (se of the mean sqrt(V/n); of the variance sqrt((m4 - V^2)/n),
// with m4 estimated from the same sample).
void expect_moments(const UqModel& m, const Eigen::MatrixXd& X, const ExactIndices& e) {
  const Eigen::VectorXd y = test_uq::evaluate(m, X).col(0);
  const double n = static_cast<double>(y.size());
  const double mean = y.mean();
  const Eigen::ArrayXd c = y.array() - mean;
  const double v = (c * c).mean(), m4 = (c * c * c * c).mean();
  EXPECT_NEAR(mean, e.mean, 5 * std::sqrt(e.variance / n)) << m.name;
  EXPECT_NEAR(v, e.variance, 5 * std::sqrt((m4 - v * v) / n)) << m.name;
}

TEST(UqTestFunctions, ModelMomentsMatchClosedFormsByMonteCarlo) {
  const int n = 400000;
  Eigen::MatrixXd u = test_uq::mc_uniform(n, 8, 11, 0);
  expect_moments(ishigami_model(), (u.leftCols(3).array() * 2 * kPi - kPi).matrix(),
                 ishigami_indices());
  expect_moments(sobol_g_model(sobol_g_salib_default_a()), u,
                 sobol_g_indices(sobol_g_salib_default_a()));
  expect_moments(pce_oracle_model(), (u.leftCols(3).array() * 2 - 1).matrix(),
                 pce_oracle_indices());
  Eigen::MatrixXd z = test_uq::mc_normal(n, 2, 11, 1);
  z.col(0).array() += 1;
  z.col(1).array() += 2;
  expect_moments(product_model(), z, product_indices(1, 1, 2, 1));
  expect_moments(
      linear_model({1, 2, 3}), u.leftCols(3),
      linear_indices({1, 2, 3}, {std::sqrt(1.0 / 12), std::sqrt(1.0 / 12), std::sqrt(1.0 / 12)},
                     {0.5, 0.5, 0.5}));
}

}  // namespace
}  // namespace apsis::compute
