// Tests of compute/uq/filtering.h on a synthetic model whose behavioural predicate depends on
// two of five inputs only, against the population KS distances computed in closed form.
#include "compute/uq/filtering.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/uq/design.h"
#include "compute/uq/empirical.h"

namespace apsis::compute {
namespace {

// X ~ U(0, 1)^5, behavioural iff X1 + 0.5 X2 < 0.8: P(B) = int_0^1 (0.8 - 0.5 s) ds = 0.55.
// Population D_1 = sup_t |F_B(t) - F_Bbar(t)| with P(X1 <= t, B) = int_0^1 min(t, 0.8 - 0.5 s) ds;
// D_2 from P(X2 <= t, B) = 0.8 t - 0.25 t^2 (maximal at t = 1/2: 0.252525...).
double population_d1() {
  double best = 0;
  for (int i = 0; i <= 100000; ++i) {
    const double t = i / 100000.0;
    double pb;
    if (t <= 0.3) {
      pb = t;
    } else if (t >= 0.8) {
      pb = 0.55;
    } else {
      const double a = 1.6 - 2 * t;  // where 0.8 - 0.5 s = t
      pb = t * a + (0.8 - 0.25) - (0.8 * a - 0.25 * a * a);
    }
    best = std::max(best, std::fabs(pb / 0.55 - (t - pb) / 0.45));
  }
  return best;
}

constexpr double kD2 = (0.4 - 0.0625) / 0.55 - (0.1 + 0.0625) / 0.45;

void check(int n_runs, Ks2Method expected_method) {
  const Eigen::MatrixXd x = monte_carlo_design(n_runs, 5, 314, 0);
  std::vector<bool> mask(n_runs);
  for (int i = 0; i < n_runs; ++i) mask[i] = x(i, 0) + 0.5 * x(i, 1) < 0.8;
  const FilteringResult r = mc_filtering(x, {"x1", "x2", "x3", "x4", "x5"}, mask, 0.01);
  ASSERT_TRUE(r.computable) << r.reason;
  EXPECT_EQ(r.method, expected_method);
  EXPECT_EQ(r.n_behavioural + r.n_other, n_runs);
  // DKW (Massart 1990) on each class (iid given the class): |D_hat - D| <= eps(n, 1e-3) +
  // eps(m, 1e-3) with probability >= 0.998.
  const double tol = dkw_epsilon(r.n_behavioural, 1e-3) + dkw_epsilon(r.n_other, 1e-3);
  EXPECT_NEAR(r.inputs[0].d, population_d1(), tol);
  EXPECT_NEAR(r.inputs[1].d, kD2, tol);
  EXPECT_EQ(r.inputs[0].rank, 1);
  EXPECT_EQ(r.inputs[1].rank, 2);
  EXPECT_TRUE(r.inputs[0].significant);
  EXPECT_TRUE(r.inputs[1].significant);
  for (int j = 2; j < 5; ++j) {
    // Unused inputs: Holm keeps the family-wise false-positive rate at 1 %.
    EXPECT_FALSE(r.inputs[j].significant) << r.inputs[j].name << " p_holm " << r.inputs[j].p_holm;
    EXPECT_LT(r.inputs[j].d, tol);
    EXPECT_GE(r.inputs[j].p_holm, r.inputs[j].p);
  }
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["inputs"].size(), 5u);
  EXPECT_EQ(j["inputs"][0]["rank"], 1);
  EXPECT_EQ(j["method"], ks2_method_name(expected_method));
  const double nn = r.n_behavioural, mm = r.n_other;
  EXPECT_NEAR(r.d_critical, std::sqrt(-std::log(0.005) / 2) * std::sqrt((nn + mm) / (nn * mm)),
              1e-15);
}

TEST(Filtering, TwoDrivingInputsExact) { check(1800, Ks2Method::Exact); }         // n m ~ 8e5
TEST(Filtering, TwoDrivingInputsStephens) { check(20000, Ks2Method::Stephens); }  // n m ~ 1e8

TEST(Filtering, PopulationDistanceSanity) {
  // The closed form above, checked at its analytic pieces: at t = 0.3 F_Bbar = 0 and
  // F_B = 0.3/0.55, so D_1 >= 0.5454; D_2 = 0.252525...
  EXPECT_GE(population_d1(), 0.3 / 0.55);
  EXPECT_NEAR(kD2, 0.2525252525, 1e-9);
}

TEST(Filtering, DegenerateClasses) {
  const Eigen::MatrixXd x = monte_carlo_design(50, 2, 1, 0);
  const FilteringResult all = mc_filtering(x, {"a", "b"}, std::vector<bool>(50, true));
  EXPECT_FALSE(all.computable);
  EXPECT_TRUE(all.inputs.empty());
  EXPECT_NE(all.reason.find("behavioural"), std::string::npos);
  EXPECT_EQ(all.n_behavioural, 50);
  const FilteringResult none = mc_filtering(x, {"a", "b"}, std::vector<bool>(50, false));
  EXPECT_FALSE(none.computable);
  EXPECT_EQ(none.n_other, 50);
  EXPECT_THROW(mc_filtering(x, {"a"}, std::vector<bool>(50, true)), std::invalid_argument);
  EXPECT_THROW(mc_filtering(x, {"a", "b"}, std::vector<bool>(49, true)), std::invalid_argument);
  // The mask helper applies the predicate row by row.
  const std::vector<bool> m =
      behavioural_mask(x, [](const Eigen::RowVectorXd& y) { return y(0) < 0.5; });
  for (int i = 0; i < 50; ++i) EXPECT_EQ(m[i], x(i, 0) < 0.5);
}

}  // namespace
}  // namespace apsis::compute
