// Tests of compute/uq/design.h: the Latin hypercube properties of McKay, Beckman and Conover
// (1979) as listed in ../shared/specs/uq-mav.md 2.3, reproducibility, stream independence and the
// independence of columns.
#include "compute/uq/design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace apsis::compute {
namespace {

// Spearman's rank correlation of two columns without ties.
double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.size());
  auto ranks = [n](const Eigen::VectorXd& v) {
    std::vector<int> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int i, int j) { return v(i) < v(j); });
    Eigen::VectorXd r(n);
    for (int k = 0; k < n; ++k) r(idx[k]) = k;
    return r;
  };
  const Eigen::VectorXd ra = ranks(a).array() - (n - 1) / 2.0,
                        rb = ranks(b).array() - (n - 1) / 2.0;
  return ra.dot(rb) / std::sqrt(ra.squaredNorm() * rb.squaredNorm());
}

TEST(Design, LhsEveryStratumHoldsOnePoint) {
  for (const LhsCentring c : {LhsCentring::Random, LhsCentring::Centred}) {
    for (const int n : {1, 2, 7, 100, 1000}) {
      const Eigen::MatrixXd u = latin_hypercube(n, 5, 42, 3, c);
      ASSERT_EQ(u.rows(), n);
      ASSERT_EQ(u.cols(), 5);
      for (int j = 0; j < 5; ++j) {
        std::vector<int> count(n, 0);
        for (int i = 0; i < n; ++i) {
          ASSERT_GT(u(i, j), 0.0);
          ASSERT_LT(u(i, j), 1.0);
          ++count[static_cast<int>(std::floor(u(i, j) * n))];
        }
        for (int s = 0; s < n; ++s)
          EXPECT_EQ(count[s], 1) << "n " << n << " column " << j << " stratum " << s;
      }
    }
  }
}

TEST(Design, CentredColumnsArePermutationsOfMidpoints) {
  const int n = 257;
  const Eigen::MatrixXd u = latin_hypercube(n, 4, 7, 0, LhsCentring::Centred);
  for (int j = 0; j < 4; ++j) {
    std::vector<double> col(u.col(j).data(), u.col(j).data() + n);
    std::sort(col.begin(), col.end());
    for (int i = 0; i < n; ++i) EXPECT_EQ(col[i], (i + 0.5) / n);
    // The mean of (i + 0.5)/N over i is 1/2 exactly; the double sum of N = 257 terms below 1
    // rounds by at most N ulp(128) / N = 3e-14.
    EXPECT_NEAR(u.col(j).mean(), 0.5, 3e-14);
  }
}

TEST(Design, ReproducibleAndStreamsDiffer) {
  const Eigen::MatrixXd a = latin_hypercube(500, 3, 11, 0);
  EXPECT_TRUE(a == latin_hypercube(500, 3, 11, 0));
  const Eigen::MatrixXd b = latin_hypercube(500, 3, 11, 1);
  const Eigen::MatrixXd c = latin_hypercube(500, 3, 12, 0);
  // Two different designs share an exact double only by accident (~N^2 2^-53).
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(a.col(j) == b.col(j));
    EXPECT_FALSE(a.col(j) == c.col(j));
  }
  EXPECT_TRUE(monte_carlo_design(100, 2, 5, 2) == monte_carlo_design(100, 2, 5, 2));
  EXPECT_FALSE(monte_carlo_design(100, 2, 5, 2) == monte_carlo_design(100, 2, 5, 3));
}

TEST(Design, AddingAColumnKeepsTheOthers) {
  const Eigen::MatrixXd a = latin_hypercube(300, 3, 99, 4);
  const Eigen::MatrixXd b = latin_hypercube(300, 6, 99, 4);
  EXPECT_TRUE(a == b.leftCols(3));
  const Eigen::MatrixXd m = monte_carlo_design(300, 2, 99, 4);
  EXPECT_TRUE(m == monte_carlo_design(300, 5, 99, 4).leftCols(2));
}

TEST(Design, ColumnsAreIndependent) {
  // Under independence Spearman's rho has mean 0 and sd 1/sqrt(N - 1); over the 45 pairs of
  // 10 columns |rho| < 4 sd fails with probability 45 x 6.3e-5 = 0.3 % (fixed seed: the test
  // is deterministic, the bound says a correct design passes it).
  const int n = 2000;
  for (const bool lhs : {true, false}) {
    const Eigen::MatrixXd u =
        lhs ? latin_hypercube(n, 10, 2026, 0) : monte_carlo_design(n, 10, 2026, 0);
    const double limit = 4.0 / std::sqrt(n - 1.0);
    for (int i = 0; i < 10; ++i) {
      for (int j = i + 1; j < 10; ++j)
        EXPECT_LT(std::fabs(spearman(u.col(i), u.col(j))), limit) << i << "," << j;
    }
  }
}

TEST(Design, MonteCarloMomentsAndUniformIndex) {
  // Mean of N uniforms: sd 1/sqrt(12 N); 5 sd bound. Uniform indices on [0, 6): counts within
  // 5 sd of N/6 (sd sqrt(N p (1 - p))).
  const int n = 100000;
  const Eigen::MatrixXd u = monte_carlo_design(n, 1, 1, 0);
  EXPECT_NEAR(u.col(0).mean(), 0.5, 5.0 / std::sqrt(12.0 * n));
  Xoshiro256pp g = sub_stream(1, 2, 3);
  std::vector<int> count(6, 0);
  for (int i = 0; i < n; ++i) ++count[uniform_index(g, 6)];
  const double sd = std::sqrt(n * (1.0 / 6) * (5.0 / 6));
  for (int c : count) EXPECT_NEAR(c, n / 6.0, 5 * sd);
}

TEST(Design, MapDesignUsesEachQuantile) {
  const Eigen::MatrixXd u = latin_hypercube(10, 2, 1, 0, LhsCentring::Centred);
  const std::vector<Distribution> d = {Distribution::uniform(-180, 180),
                                       Distribution::normal(0, 0.3)};
  const Eigen::MatrixXd x = map_design(u, d);
  for (int i = 0; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(x(i, 0), -180 + 360 * u(i, 0));
    EXPECT_DOUBLE_EQ(x(i, 1), d[1].quantile(u(i, 1)));
  }
  EXPECT_THROW(map_design(u, {d[0]}), std::invalid_argument);
}

}  // namespace
}  // namespace apsis::compute
