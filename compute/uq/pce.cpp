// compute/uq/pce.cpp: see the header.
#include "compute/uq/pce.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace apsis::compute {
namespace {

// The non-zero entries of a multi-index as (input, degree) pairs: a term of degree 3 in 28
// inputs touches at most 3 of them.
using SparseTerm = std::vector<std::pair<int, int>>;

SparseTerm sparse(const MultiIndex& a) {
  SparseTerm t;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] > 0) t.emplace_back(static_cast<int>(i), a[i]);
  return t;
}

int max_degree(const std::vector<MultiIndex>& indices) {
  int p = 0;
  for (const MultiIndex& a : indices)
    for (int d : a) p = std::max(p, d);
  return p;
}

}  // namespace

uint64_t pce_basis_size(int k, int p) {
  if (k < 0 || p < 0) throw std::invalid_argument("pce_basis_size: k and p must be >= 0");
  // C(k + p, p) = prod_{j=1..p} (k + j) / j; each partial product is itself a binomial
  // coefficient C(k + j, j), so the division is exact.
  unsigned __int128 c = 1;
  for (int j = 1; j <= p; ++j) {
    c = c * static_cast<unsigned>(k + j) / static_cast<unsigned>(j);
    if (c > static_cast<unsigned __int128>(std::numeric_limits<int64_t>::max())) {
      throw std::invalid_argument("pce_basis_size: C(k + p, p) exceeds 2^63");
    }
  }
  return static_cast<uint64_t>(c);
}

std::vector<MultiIndex> total_degree_indices(int k, int p, int max_interaction, double q) {
  if (k < 1 || p < 0 || !(q > 0 && q <= 1)) {
    throw std::invalid_argument("total_degree_indices: need k >= 1, p >= 0 and 0 < q <= 1");
  }
  const int r = max_interaction > 0 ? max_interaction : k;
  // (sum alpha_i^q)^(1/q) <= p  <=>  sum alpha_i^q <= p^q; a relative 1e-12 keeps the borderline
  // terms (e.g. q = 1: sum = p exactly) despite pow's rounding.
  const double q_budget = std::pow(static_cast<double>(p), q) * (1 + 1e-12);
  std::vector<MultiIndex> out;
  MultiIndex a(k, 0);
  // Depth-first over inputs; pruned on remaining degree, non-zero count and q-norm budget,
  // all three monotone along the recursion, so only admissible prefixes are visited.
  std::function<void(int, int, int, double)> visit = [&](int i, int left, int nonzero,
                                                         double qsum) {
    if (i == k) {
      out.push_back(a);
      return;
    }
    for (int d = 0; d <= left; ++d) {
      if (d > 0 && nonzero == r) break;
      const double qs = d > 0 ? qsum + std::pow(static_cast<double>(d), q) : qsum;
      if (qs > q_budget) break;
      a[i] = d;
      visit(i + 1, left - d, nonzero + (d > 0), qs);
    }
    a[i] = 0;
  };
  visit(0, p, 0, 0.0);
  auto degree = [](const MultiIndex& m) {
    int s = 0;
    for (int d : m) s += d;
    return s;
  };
  std::sort(out.begin(), out.end(), [&](const MultiIndex& x, const MultiIndex& y) {
    const int dx = degree(x), dy = degree(y);
    if (dx != dy) return dx < dy;
    return x > y;  // lexicographically descending
  });
  return out;
}

void orthonormal_polynomials(Germ germ, int p, double xi, double* out) {
  out[0] = 1;
  if (p == 0) return;
  if (germ == Germ::Hermite) {
    // h_n = He_n / sqrt(n!): h_{n+1} = (xi h_n - sqrt(n) h_{n-1}) / sqrt(n + 1).
    out[1] = xi;
    for (int n = 1; n < p; ++n) {
      out[n + 1] = (xi * out[n] - std::sqrt(static_cast<double>(n)) * out[n - 1]) /
                   std::sqrt(static_cast<double>(n + 1));
    }
  } else {
    // Plain P_n by Bonnet's recurrence, then the factor sqrt(2n + 1) (|P_n| <= 1 on [-1, 1]).
    double pm = 1, pn = xi;
    out[1] = std::sqrt(3.0) * xi;
    for (int n = 1; n < p; ++n) {
      const double pn1 = ((2 * n + 1) * xi * pn - n * pm) / (n + 1);
      pm = pn;
      pn = pn1;
      out[n + 1] = std::sqrt(2.0 * (n + 1) + 1) * pn;
    }
  }
}

double orthonormal_polynomial(Germ germ, int n, double xi) {
  std::vector<double> v(static_cast<size_t>(n) + 1);
  orthonormal_polynomials(germ, n, xi, v.data());
  return v.back();
}

Eigen::MatrixXd pce_design_matrix(const Eigen::MatrixXd& xi, const std::vector<Germ>& germs,
                                  const std::vector<MultiIndex>& indices) {
  const Eigen::Index n = xi.rows(), k = xi.cols();
  if (static_cast<Eigen::Index>(germs.size()) != k) {
    throw std::invalid_argument("pce_design_matrix: one germ per column of xi");
  }
  const int p = max_degree(indices);
  // poly[i](j, d) = psi_d(xi(j, i)) for input i.
  std::vector<Eigen::MatrixXd> poly(k, Eigen::MatrixXd(n, p + 1));
  std::vector<double> buf(p + 1);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      orthonormal_polynomials(germs[i], p, xi(j, i), buf.data());
      for (int d = 0; d <= p; ++d) poly[i](j, d) = buf[d];
    }
  }
  Eigen::MatrixXd psi(n, static_cast<Eigen::Index>(indices.size()));
  for (size_t t = 0; t < indices.size(); ++t) {
    if (static_cast<Eigen::Index>(indices[t].size()) != k) {
      throw std::invalid_argument("pce_design_matrix: multi-index of the wrong length");
    }
    auto col = psi.col(static_cast<Eigen::Index>(t));
    col.setOnes();
    for (const auto& [i, d] : sparse(indices[t])) col.array() *= poly[i].col(d).array();
  }
  return psi;
}

PceFit fit_pce(const Eigen::MatrixXd& xi, const std::vector<Germ>& germs, const Eigen::MatrixXd& y,
               const std::vector<MultiIndex>& indices) {
  const Eigen::Index n = xi.rows(), k = xi.cols(), P = static_cast<Eigen::Index>(indices.size());
  const Eigen::Index outputs = y.cols();
  if (y.rows() != n) throw std::invalid_argument("fit_pce: xi and y differ in rows");
  if (P < 1) throw std::invalid_argument("fit_pce: empty basis");
  if (n < P) {
    throw std::invalid_argument("fit_pce: " + std::to_string(n) + " design points for " +
                                std::to_string(P) + " terms; least squares needs N >= P");
  }
  PceFit fit;
  fit.germs = germs;
  fit.indices = indices;
  fit.n = static_cast<int>(n);

  Eigen::MatrixXd psi = pce_design_matrix(xi, germs, indices);
  // Factorised in place in a copy: Psi itself is needed below for the fitted values and the
  // hat diagonal.
  Eigen::MatrixXd factor = psi;
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(factor);
  const auto R = qr.matrixQR().topLeftCorner(P, P).triangularView<Eigen::Upper>();
  const double rmax = qr.matrixQR().diagonal().cwiseAbs().maxCoeff();
  for (Eigen::Index t = 0; t < P; ++t) {
    if (!(std::fabs(qr.matrixQR()(t, t)) > 1e-10 * rmax)) {
      throw std::invalid_argument("fit_pce: the regression matrix is rank-deficient (term " +
                                  std::to_string(t) + "); use more or better-spread points");
    }
  }
  // c = R^-1 (Q^T y)_(1..P): the reflectors applied to the outputs only (4 N P flops each).
  const Eigen::MatrixXd qty = qr.householderQ().adjoint() * y;
  fit.coefficients = R.solve(qty.topRows(P));
  const Eigen::MatrixXd resid = y - psi * fit.coefficients;
  // Hat diagonal h_jj = |row j of Q_1|^2 with the thin Q_1 = Psi R^-1, by a triangular solve
  // on the right (N P^2 flops; forming Q_1 from the reflectors took twice as long as the QR).
  R.solveInPlace<Eigen::OnTheRight>(psi);
  const Eigen::VectorXd h = psi.rowwise().squaredNorm();
  fit.max_leverage = h.maxCoeff();

  fit.mean.resize(outputs);
  fit.variance.resize(outputs);
  fit.loo_error.resize(outputs);
  fit.empirical_error.resize(outputs);
  fit.S = Eigen::MatrixXd::Zero(k, outputs);
  fit.ST = Eigen::MatrixXd::Zero(k, outputs);
  std::vector<SparseTerm> terms;
  for (const MultiIndex& a : indices) terms.push_back(sparse(a));
  for (Eigen::Index o = 0; o < outputs; ++o) {
    const auto c = fit.coefficients.col(o);
    double d = 0, c0 = 0;
    for (Eigen::Index t = 0; t < P; ++t) {
      const double c2 = c[t] * c[t];
      if (terms[t].empty()) {
        c0 += c[t];  // the constant term (only one in a valid basis)
        continue;
      }
      d += c2;
      if (terms[t].size() == 1) fit.S(terms[t][0].first, o) += c2;
      for (const auto& [i, deg] : terms[t]) fit.ST(i, o) += c2;
    }
    fit.mean[o] = c0;
    fit.variance[o] = d;
    if (d > 0) {
      fit.S.col(o) /= d;
      fit.ST.col(o) /= d;
    }
    const double var_y =
        n > 1 ? (y.col(o).array() - y.col(o).mean()).square().sum() / static_cast<double>(n - 1)
              : 0;
    const Eigen::ArrayXd loo = resid.col(o).array() / (1 - h.array());
    fit.loo_error[o] = var_y > 0 ? loo.square().mean() / var_y : 0;
    fit.empirical_error[o] = var_y > 0 ? resid.col(o).squaredNorm() / n / var_y : 0;
  }
  return fit;
}

Eigen::MatrixXd pce_predict(const PceFit& fit, const Eigen::MatrixXd& xi) {
  return pce_design_matrix(xi, fit.germs, fit.indices) * fit.coefficients;
}

}  // namespace apsis::compute
