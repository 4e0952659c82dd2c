// Tests of compute/uq/cart.h against the spec's hand oracle (uq-mav.md 2.6) and scikit-learn's
// DecisionTreeClassifier(criterion="entropy") (tests/fixtures/cart_oracle.json, made by
// tests/fixtures/make_cart_oracle.py).
#include "compute/uq/cart.h"

#include <gtest/gtest.h>

#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

TEST(Cart, SpecOracle) {
  // Spec 2.6 [computed], 6 decimals: root entropy 0.970951 bits; best split x1 <= 5.5, gain
  // 0.609987 (left {0,0,0,1,0}, right pure); on x2 alone x2 <= 2.5, gain 0.170951.
  Eigen::MatrixXd X(10, 2);
  X << 1, 5, 2, 3, 3, 8, 4, 1, 5, 7, 6, 2, 7, 9, 8, 4, 9, 6, 10, 10;
  const std::vector<int> y = {0, 0, 0, 1, 0, 1, 1, 1, 1, 1};
  CartOptions o;
  o.max_depth = 1;
  const CartTree t = fit_cart(X, y, 2, o);
  ASSERT_EQ(t.nodes.size(), 3u);
  EXPECT_NEAR(t.nodes[0].entropy, 0.970951, 5e-7);
  EXPECT_EQ(t.nodes[0].input, 0);
  EXPECT_EQ(t.nodes[0].threshold, 5.5);
  EXPECT_NEAR(t.nodes[0].gain, 0.609987, 5e-7);
  EXPECT_EQ(t.nodes[1].class_count, (std::vector<int>{4, 1}));
  EXPECT_EQ(t.nodes[2].class_count, (std::vector<int>{0, 5}));
  EXPECT_EQ(t.nodes[2].entropy, 0);
  EXPECT_EQ(t.importance, (std::vector<double>{1, 0}));
  const CartTree t2 = fit_cart(X.col(1), y, 2, o);
  EXPECT_EQ(t2.nodes[0].threshold, 2.5);
  EXPECT_NEAR(t2.nodes[0].gain, 0.170951, 5e-7);
  // Rules: left leaf majority 0 (4 of 5), right leaf 1 (5 of 5).
  EXPECT_EQ(cart_rules(t, {"x1", "x2"}, {"behavioural", "non-behavioural"}),
            (std::vector<std::string>{"x1 <= 5.5 -> behavioural, 4 of 5",
                                      "x1 > 5.5 -> non-behavioural, 5 of 5"}));
  const double x[2] = {7, 0};
  EXPECT_EQ(cart_leaf(t, x), 2);
}

TEST(Cart, SpecOracleDepth2Rules) {
  // By hand on the spec 2.6 data: the left child {x1 = 1..5}, classes {0,0,0,1,0}, is split
  // best by x2 <= 2 (x2 = 1 isolates the one 1: gain H(0.2) = 0.721928 bits, both sides pure),
  // beating x1 <= 3.5 (gain 0.721928 - 0.4 = 0.321928); the right child is pure.
  Eigen::MatrixXd X(10, 2);
  X << 1, 5, 2, 3, 3, 8, 4, 1, 5, 7, 6, 2, 7, 9, 8, 4, 9, 6, 10, 10;
  const std::vector<int> y = {0, 0, 0, 1, 0, 1, 1, 1, 1, 1};
  CartOptions o;
  o.max_depth = 2;
  const CartTree t = fit_cart(X, y, 2, o);
  ASSERT_EQ(t.nodes.size(), 5u);
  EXPECT_EQ(t.nodes[1].input, 1);
  EXPECT_EQ(t.nodes[1].threshold, 2);  // midpoint of x2 = 1 and 3
  EXPECT_NEAR(t.nodes[1].gain, 0.721928, 5e-7);
  EXPECT_EQ(
      cart_rules(t, {"x1", "x2"}, {"ok", "bad"}),
      (std::vector<std::string>{"x1 <= 5.5 and x2 <= 2 -> bad, 1 of 1",
                                "x1 <= 5.5 and x2 > 2 -> ok, 4 of 4", "x1 > 5.5 -> bad, 5 of 5"}));
  // Importances: root (10/10)(0.970951 - 0.5 * 0.721928) and node 1 (5/10) 0.721928 (both
  // children pure), normalised: x1 0.609987 / 0.970951, x2 0.360964 / 0.970951.
  EXPECT_NEAR(t.importance[0], 0.609987 / 0.970951, 1e-6);
  EXPECT_NEAR(t.importance[1], 0.360964 / 0.970951, 1e-6);
}

TEST(Cart, RulesKeepTheTightestBounds) {
  // x = 1..6 with classes 0 0 1 1 0 0: the root's x <= 2.5 and x <= 4.5 tie (gain
  // H(1/3) - 4/6 = 0.2516 bits each), the lower wins; the right child then cuts x <= 4.5, so the
  // last leaf's path "x > 2.5 and x > 4.5" reads "x > 4.5".
  Eigen::MatrixXd X(6, 1);
  X << 1, 2, 3, 4, 5, 6;
  CartOptions o;
  o.max_depth = 2;
  const CartTree t = fit_cart(X, {0, 0, 1, 1, 0, 0}, 2, o);
  EXPECT_EQ(cart_rules(t, {"x"}, {"a", "b"}),
            (std::vector<std::string>{"x <= 2.5 -> a, 2 of 2", "x > 2.5 and x <= 4.5 -> b, 2 of 2",
                                      "x > 4.5 -> a, 2 of 2"}));
}

TEST(Cart, TieBreakLowestInputThenThreshold) {
  // Two identical columns, and a label with two equally good thresholds on each (x <= 1.5 and
  // x <= 4.5 each cut off one pure sample of class 1): input 0 and the lower threshold win.
  Eigen::MatrixXd X(5, 2);
  X << 1, 1, 2, 2, 3, 3, 4, 4, 5, 5;
  const std::vector<int> y = {1, 0, 0, 0, 1};
  CartOptions o;
  o.max_depth = 1;
  const CartTree t = fit_cart(X, y, 2, o);
  EXPECT_EQ(t.nodes[0].input, 0);
  EXPECT_EQ(t.nodes[0].threshold, 1.5);
}

TEST(Cart, MatchesScikitLearn) {
  const nlohmann::json j = test::load_json(test::source_dir() / "tests/fixtures/cart_oracle.json");
  for (const auto& c : j["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const auto rows = c["X"].get<std::vector<std::vector<double>>>();
    Eigen::MatrixXd X(rows.size(), rows[0].size());
    for (size_t r = 0; r < rows.size(); ++r)
      for (size_t f = 0; f < rows[r].size(); ++f) X(r, f) = rows[r][f];
    CartOptions o;
    o.max_depth = c["max_depth"];
    o.min_samples_leaf = c["min_samples_leaf"];
    o.min_impurity_decrease = c["min_impurity_decrease"];
    o.class_weight = c["class_weight"].get<std::vector<double>>();
    const CartTree t = fit_cart(X, c["y"].get<std::vector<int>>(), c["n_classes"], o);
    const auto& nodes = c["nodes"];
    ASSERT_EQ(t.nodes.size(), nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
      const auto& e = nodes[i];
      const CartNode& nd = t.nodes[i];
      EXPECT_EQ(nd.input, e["input"].get<int>()) << "node " << i;
      // The same midpoint of the same float32-representable values: exact.
      EXPECT_EQ(nd.threshold, e["threshold"].get<double>()) << "node " << i;
      EXPECT_EQ(nd.n, e["n"].get<int>()) << "node " << i;
      EXPECT_NEAR(nd.weight, e["weight"].get<double>(), 1e-9) << "node " << i;
      EXPECT_NEAR(nd.entropy, e["entropy"].get<double>(), 1e-12) << "node " << i;
      const auto w = e["class_weighted"].get<std::vector<double>>();
      for (size_t k = 0; k < w.size(); ++k) EXPECT_NEAR(nd.class_weighted[k], w[k], 1e-9);
      EXPECT_EQ(nd.left, e["left"].get<int>()) << "node " << i;
      EXPECT_EQ(nd.right, e["right"].get<int>()) << "node " << i;
    }
    const auto imp = c["importance"].get<std::vector<double>>();
    for (size_t f = 0; f < imp.size(); ++f) EXPECT_NEAR(t.importance[f], imp[f], 1e-12) << f;
  }
}

TEST(Cart, BadInput) {
  Eigen::MatrixXd X(3, 1);
  X << 1, 2, 3;
  EXPECT_THROW(fit_cart(X, {0, 1}, 2), std::invalid_argument);
  EXPECT_THROW(fit_cart(X, {0, 1, 2}, 2), std::invalid_argument);
  CartOptions o;
  o.class_weight = {1};
  EXPECT_THROW(fit_cart(X, {0, 1, 1}, 2, o), std::invalid_argument);
}

}  // namespace
}  // namespace apsis::compute
