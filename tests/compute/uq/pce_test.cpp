// Tests of compute/uq/pce.h: index-set sizes against the binomial formula and the spec's counts,
// orthonormality by Gauss quadrature (Golub-Welsch nodes from the textbook Jacobi matrices),
// exactly representable functions, Ishigami against its closed form (spec uq-mav.md 3.1) and
// the leave-one-out error of exact and pure-noise data.
#include "compute/uq/pce.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "compute/uq/test_functions.h"
#include "tests/compute/uq/mc_design.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Pce, IndexSetSizes) {
  // C(k + p, p) by lgamma, independent of pce_basis_size's integer product.
  for (int k : {1, 2, 3, 5, 10, 28}) {
    for (int p = 0; p <= (k == 28 ? 3 : 5); ++p) {
      const double c = std::round(
          std::exp(std::lgamma(k + p + 1.0) - std::lgamma(k + 1.0) - std::lgamma(p + 1.0)));
      const auto set = total_degree_indices(k, p);
      EXPECT_EQ(static_cast<double>(set.size()), c) << k << " " << p;
      EXPECT_EQ(static_cast<double>(pce_basis_size(k, p)), c) << k << " " << p;
      // Distinct, constant first, degrees non-decreasing.
      EXPECT_EQ(std::set<MultiIndex>(set.begin(), set.end()).size(), set.size());
      EXPECT_EQ(set.front(), MultiIndex(k, 0));
    }
  }
  // Spec 2.7: 28 inputs, degree 3 with interaction order 2 -> 1 + 84 + 1134 = 1219; full
  // degree 2 -> 435.
  EXPECT_EQ(total_degree_indices(28, 3, 2).size(), 1219u);
  EXPECT_EQ(total_degree_indices(28, 2).size(), 435u);
  // Hyperbolic q = 0.5, k = 2, p = 3: sqrt(a1) + sqrt(a2) <= sqrt(3) keeps the 7 univariate
  // terms (0,0), (1,0), (0,1), (2,0), (0,2), (3,0), (0,3); (1,1) has norm 4 > 3 (by hand).
  const auto hyp = total_degree_indices(2, 3, 0, 0.5);
  EXPECT_EQ(hyp, (std::vector<MultiIndex>{{0, 0}, {1, 0}, {0, 1}, {2, 0}, {0, 2}, {3, 0}, {0, 3}}));
  EXPECT_THROW(total_degree_indices(0, 2), std::invalid_argument);
}

// Gauss quadrature of the germ's probability measure with m nodes (exact to degree 2m - 1) by
// Golub and Welsch (1969): eigenvalues of the symmetric Jacobi matrix of the monic recurrence,
// weights = squared first eigenvector components. Off-diagonals: Legendre n / sqrt(4n^2 - 1),
// probabilists' Hermite sqrt(n) (Abramowitz and Stegun 22.7).
void gauss(Germ g, int m, Eigen::VectorXd& x, Eigen::VectorXd& w) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, m);
  for (int n = 1; n < m; ++n) {
    J(n, n - 1) = J(n - 1, n) =
        g == Germ::Legendre ? n / std::sqrt(4.0 * n * n - 1) : std::sqrt(static_cast<double>(n));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
  x = es.eigenvalues();
  w = es.eigenvectors().row(0).array().square();
}

TEST(Pce, PolynomialsAreOrthonormal) {
  // 14 nodes integrate products up to degree 27 exactly: all pairs of degree <= 12.
  for (Germ g : {Germ::Legendre, Germ::Hermite}) {
    Eigen::VectorXd x, w;
    gauss(g, 14, x, w);
    const int p = 12;
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(p + 1, p + 1);
    std::vector<double> v(p + 1);
    for (int q = 0; q < x.size(); ++q) {
      orthonormal_polynomials(g, p, x[q], v.data());
      for (int a = 0; a <= p; ++a)
        for (int b = 0; b <= p; ++b) gram(a, b) += w[q] * v[a] * v[b];
    }
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(p + 1, p + 1)).cwiseAbs().maxCoeff(), 1e-11)
        << (g == Germ::Legendre ? "Legendre" : "Hermite");
  }
  // Hand values: He_3(2) = 8 - 6 = 2, / sqrt(3!); P_2(0.5) = (3/4 - 1)/2 = -1/8, * sqrt(5).
  EXPECT_NEAR(orthonormal_polynomial(Germ::Hermite, 3, 2.0), 2 / std::sqrt(6.0), 1e-15);
  EXPECT_NEAR(orthonormal_polynomial(Germ::Legendre, 2, 0.5), -0.125 * std::sqrt(5.0), 1e-15);
}

TEST(Pce, ExactOracleDegree2) {
  // Spec 3.3: xi1 + xi2^2 + xi1 xi3 on U(-1, 1)^3 is a degree-2 Legendre expansion, so least
  // squares on any 30 points recovers it to round-off.
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(30, 3, 8, 0).array() * 2 - 1).matrix();
  const Eigen::MatrixXd y = test_uq::evaluate(pce_oracle_model(), xi);
  const std::vector<Germ> germs(3, Germ::Legendre);
  const PceFit fit = fit_pce(xi, germs, y, total_degree_indices(3, 2));
  const ExactIndices e = pce_oracle_indices();
  EXPECT_NEAR(fit.mean[0], e.mean, 1e-12);
  EXPECT_NEAR(fit.variance[0], e.variance, 1e-12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fit.S(i, 0), e.S[i], 1e-10) << i;
    EXPECT_NEAR(fit.ST(i, 0), e.ST[i], 1e-10) << i;
  }
  EXPECT_LT(fit.loo_error[0], 1e-20);
  // The prediction at fresh points equals the function.
  const Eigen::MatrixXd xt = (test_uq::mc_uniform(50, 3, 8, 1).array() * 2 - 1).matrix();
  EXPECT_LT(
      (pce_predict(fit, xt) - test_uq::evaluate(pce_oracle_model(), xt)).cwiseAbs().maxCoeff(),
      1e-12);
}

TEST(Pce, HermiteExact) {
  // y = 3 + 2 xi1 + xi2^2 with xi ~ N(0, 1): xi2^2 = 1 + sqrt(2) (He_2/sqrt(2)), so
  // mean 4, coefficient of He_1(xi1) 2 and of the normalised He_2(xi2) sqrt(2); V = 4 + 2.
  const Eigen::MatrixXd xi = test_uq::mc_normal(40, 2, 3, 0);
  Eigen::MatrixXd y(40, 1);
  y.col(0) = (3 + 2 * xi.col(0).array() + xi.col(1).array().square()).matrix();
  const PceFit fit = fit_pce(xi, {Germ::Hermite, Germ::Hermite}, y, total_degree_indices(2, 3));
  EXPECT_NEAR(fit.mean[0], 4, 1e-12);
  EXPECT_NEAR(fit.variance[0], 6, 1e-11);
  EXPECT_NEAR(fit.S(0, 0), 4.0 / 6, 1e-12);
  EXPECT_NEAR(fit.ST(1, 0), 2.0 / 6, 1e-12);
}

TEST(Pce, IshigamiDegree10) {
  // Spec 3.1: total degree 10 (P = 286), N = 2P, Legendre germ xi = x / pi: atol 5e-3 on S and
  // ST, 0.02 on the mean, 0.1 on V (spec's LHS; plain MC here).
  const auto indices = total_degree_indices(3, 10);
  ASSERT_EQ(indices.size(), 286u);
  const int n = 2 * 286;
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(n, 3, 31, 0).array() * 2 - 1).matrix();
  const Eigen::MatrixXd y = test_uq::evaluate(ishigami_model(), (xi * kPi).eval());
  const PceFit fit = fit_pce(xi, std::vector<Germ>(3, Germ::Legendre), y, indices);
  const ExactIndices e = ishigami_indices();
  EXPECT_NEAR(fit.mean[0], e.mean, 0.02);
  EXPECT_NEAR(fit.variance[0], e.variance, 0.1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fit.S(i, 0), e.S[i], 5e-3) << i;
    EXPECT_NEAR(fit.ST(i, 0), e.ST[i], 5e-3) << i;
  }
  std::printf(
      "Ishigami PCE p=10 N=%d: mean %.5f V %.5f S %.5f %.5f %.5f ST %.5f %.5f %.5f LOO %.2e\n", n,
      fit.mean[0], fit.variance[0], fit.S(0, 0), fit.S(1, 0), fit.S(2, 0), fit.ST(0, 0),
      fit.ST(1, 0), fit.ST(2, 0), fit.loo_error[0]);
}

TEST(Pce, LooOfNoiseIsAboutOne) {
  // Pure noise y ~ N(0, 1) independent of xi: no expansion predicts it, so the LOO error is
  // var(noise) (1 + O(P/N)) / var(y) ~ 1: within [0.95, 1.1] for P = 10, N = 2000 (the sample
  // variance's own relative sd is sqrt(2/N) = 3 %).
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(2000, 3, 4, 0).array() * 2 - 1).matrix();
  const Eigen::MatrixXd y = test_uq::mc_normal(2000, 1, 4, 1);
  const PceFit fit =
      fit_pce(xi, std::vector<Germ>(3, Germ::Legendre), y, total_degree_indices(3, 2));
  EXPECT_GT(fit.loo_error[0], 0.95);
  EXPECT_LT(fit.loo_error[0], 1.1);
  EXPECT_LT(fit.empirical_error[0], fit.loo_error[0]);  // in-sample error is optimistic
}

TEST(Pce, LooMatchesBruteForceRefits) {
  // The hat-diagonal shortcut against its definition: refit without point j (Eigen's
  // column-pivoting QR on the design matrix minus row j), predict y_j, average the squared
  // misses, divide by the sample variance. Ishigami, degree 3 (20 terms), 45 points.
  const int n = 45;
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(n, 3, 12, 0).array() * 2 - 1).matrix();
  const Eigen::MatrixXd y = test_uq::evaluate(ishigami_model(), (xi * kPi).eval());
  const std::vector<Germ> g(3, Germ::Legendre);
  const auto idx = total_degree_indices(3, 3);
  const Eigen::MatrixXd psi = pce_design_matrix(xi, g, idx);
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    Eigen::MatrixXd a(n - 1, psi.cols());
    Eigen::VectorXd b(n - 1);
    for (int r = 0, q = 0; r < n; ++r) {
      if (r == j) continue;
      a.row(q) = psi.row(r);
      b[q++] = y(r, 0);
    }
    const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
    sum += std::pow(y(j, 0) - psi.row(j).dot(c), 2);
  }
  const double var = (y.col(0).array() - y.col(0).mean()).square().sum() / (n - 1);
  const PceFit fit = fit_pce(xi, g, y, idx);
  EXPECT_NEAR(fit.loo_error[0], sum / n / var, 1e-10 * (sum / n / var));
  EXPECT_GT(fit.loo_error[0], 0.01);  // a degree-3 fit of Ishigami is poor: the check has teeth
}

TEST(Pce, MultipleOutputsAndErrors) {
  // Two outputs fitted together equal the single fits (one factorisation, column by column).
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(60, 3, 9, 0).array() * 2 - 1).matrix();
  Eigen::MatrixXd y(60, 2);
  y.col(0) = test_uq::evaluate(ishigami_model(), (xi * kPi).eval()).col(0);
  y.col(1) = test_uq::evaluate(pce_oracle_model(), xi).col(0);
  const std::vector<Germ> g(3, Germ::Legendre);
  const auto idx = total_degree_indices(3, 3);
  const PceFit both = fit_pce(xi, g, y, idx);
  const PceFit one = fit_pce(xi, g, y.col(0), idx);
  EXPECT_LT((both.coefficients.col(0) - one.coefficients.col(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(both.loo_error[0], one.loo_error[0], 1e-12);
  EXPECT_THROW(fit_pce(xi.topRows(19), g, y.topRows(19), idx), std::invalid_argument);  // 19 < 20
  Eigen::MatrixXd degenerate = xi;
  degenerate.col(2).setConstant(0.3);  // xi3 constant: Psi rank-deficient
  EXPECT_THROW(fit_pce(degenerate, g, y, idx), std::invalid_argument);
}

}  // namespace
}  // namespace apsis::compute
