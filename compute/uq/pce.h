// compute/uq/pce.h: polynomial chaos expansion metamodel by least squares (spec uq-mav.md 2.7):
// multi-index sets, orthonormal Hermite and Legendre polynomials, one Householder QR shared by
// every output, the leave-one-out error, and Sobol indices from the coefficients (Sudret 2008;
// Xiu and Karniadakis 2002; Blatman and Sudret 2011 for the LOO error).
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "compute/uq/germ.h"

namespace apsis::compute {

// A multi-index alpha: the degree of each of the k inputs' polynomial in one basis term.
using MultiIndex = std::vector<int>;

// The multi-indices of k inputs with total degree |alpha| <= p, at most `max_interaction`
// non-zero entries (<= 0: no limit) and, when q < 1, the hyperbolic truncation
// (sum_i alpha_i^q)^(1/q) <= p (Blatman and Sudret 2011; q = 1 is the total-degree set).
// Order: by total degree, then lexicographically descending (so (1,0,0) before (0,1,0));
// the first is the constant term. Full set size C(k + p, p) (checked by pce_basis_size).
// Throws std::invalid_argument for k < 1, p < 0 or q outside (0, 1].
std::vector<MultiIndex> total_degree_indices(int k, int p, int max_interaction = 0, double q = 1.0);

// C(k + p, p), the size of the full total-degree set (overflow-checked, throws beyond 2^63).
uint64_t pce_basis_size(int k, int p);

// Orthonormal polynomials of degree 0..p at xi, written to out[0..p] [-]:
//   Hermite (xi ~ N(0, 1)):   He_n / sqrt(n!), He_{n+1} = xi He_n - n He_{n-1};
//   Legendre (xi ~ U(-1, 1)): sqrt(2n + 1) P_n, (n+1) P_{n+1} = (2n+1) xi P_n - n P_{n-1}.
// Each recurrence is run directly in its normalised form, so that He_n / sqrt(n!) does not
// overflow at high degree.
void orthonormal_polynomials(Germ germ, int p, double xi, double* out);
double orthonormal_polynomial(Germ germ, int n, double xi);

// The regression matrix Psi (N x P): Psi(j, t) = prod_i psi_{alpha_t,i}(xi(j, i)) with each
// input's germ. xi is N x k in germ space (standard normal or U(-1, 1) values).
Eigen::MatrixXd pce_design_matrix(const Eigen::MatrixXd& xi, const std::vector<Germ>& germs,
                                  const std::vector<MultiIndex>& indices);

// A fitted expansion of several outputs on one basis.
struct PceFit {
  std::vector<Germ> germs;
  std::vector<MultiIndex> indices;  // P terms; indices[0] is the constant
  int n = 0;                        // experimental design size N
  Eigen::MatrixXd coefficients;     // P x outputs, on the orthonormal basis
  // Per output (outputs entries): mean = c_0; variance D = sum_{alpha != 0} c_alpha^2;
  // leave-one-out error eps_LOO = mean_j[((y_j - yhat_j)/(1 - h_jj))^2] / var(y), with the
  // sample variance (N - 1) of the design's y and h the hat-matrix diagonal; the relative
  // empirical error mean_j (y_j - yhat_j)^2 / var(y) beside it.
  Eigen::VectorXd mean, variance, loo_error, empirical_error;
  // k x outputs: S_i = sum over alpha with only alpha_i > 0 of c^2 / D; ST_i = sum over
  // alpha_i > 0 of c^2 / D (Sudret 2008). 0 for an output with D = 0.
  Eigen::MatrixXd S, ST;
  double max_leverage = 0;  // max_j h_jj: near 1 means the LOO error is unreliable
};

// Ordinary least squares of y (N x outputs) on the basis at xi (N x k) by one Householder QR of
// Psi (Golub and Van Loan 5.3), shared by every output: coefficients R^-1 Q^T y, the hat
// diagonal from the rows of the thin Q = Psi R^-1. Memory: two N x P matrices (10,000 x 1219:
// 195 MB); time at that size ~3.3 s of one core (Eigen 3.4, -O3, no BLAS). Throws
// std::invalid_argument when N < P, when shapes disagree, or when Psi is numerically
// rank-deficient (|R_tt| < 1e-10 max |R_tt|).
PceFit fit_pce(const Eigen::MatrixXd& xi, const std::vector<Germ>& germs, const Eigen::MatrixXd& y,
               const std::vector<MultiIndex>& indices);

// The expansion's prediction at xi (M x k): M x outputs.
Eigen::MatrixXd pce_predict(const PceFit& fit, const Eigen::MatrixXd& xi);

}  // namespace apsis::compute
