// compute/uq/test_functions.h: the analytic test functions of the UQ methods, each as a UqModel
// and with its closed-form mean, variance and Sobol indices (spec uq-mav.md 3.1-3.3), so that
// the pick-freeze and PCE estimators can be checked against exact values.
#pragma once
#include <vector>

#include "compute/uq/model.h"

namespace apsis::compute {

// Exact mean, variance and Sobol indices of a test function (Sobol 1993 definitions:
// S_i = Var(E[Y|X_i]) / Var(Y), ST_i = E[Var(Y|X_~i)] / Var(Y)) [-, except mean and variance,
// which are in the output's units and units squared].
struct ExactIndices {
  double mean = 0;
  double variance = 0;
  std::vector<double> S;   // first order, one per input
  std::vector<double> ST;  // total order, one per input
};

// Ishigami and Homma (1990): f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi) [rad].
// Closed forms (spec 3.1; V13 as corrected in SciPy's test, not the Saltelli 2007 book's):
// V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2/2, V2 = a^2/8, V3 = 0,
// V13 = 8 b^2 pi^8/225, mean a/2.
double ishigami(double a, double b, const double* x);
UqModel ishigami_model(double a = 7, double b = 0.1);
ExactIndices ishigami_indices(double a = 7, double b = 0.1);

// Sobol G function (Saltelli et al. 2008, the Primer): f = prod_i (|4 x_i - 2| + a_i)/(1 + a_i),
// x_i ~ U(0, 1). V_i = 1/(3 (1 + a_i)^2), V = prod(1 + V_i) - 1, S_i = V_i / V,
// ST_i = V_i prod_{j != i}(1 + V_j) / V; mean 1.
double sobol_g(const std::vector<double>& a, const double* x);
UqModel sobol_g_model(const std::vector<double>& a);
ExactIndices sobol_g_indices(const std::vector<double>& a);
// SALib's default a = [0, 1, 4.5, 9, 99, 99, 99, 99].
std::vector<double> sobol_g_salib_default_a();

// Linear additive f = sum_i c_i x_i with independent x_i of mean mu_i and sd sigma_i (any
// distributions): S_i = ST_i = c_i^2 sigma_i^2 / sum_j c_j^2 sigma_j^2, mean sum_i c_i mu_i.
UqModel linear_model(const std::vector<double>& c);
ExactIndices linear_indices(const std::vector<double>& c, const std::vector<double>& sigma,
                            const std::vector<double>& mu);

// Product f = x1 x2 with independent x1 (mean mu1, sd s1) and x2 (mu2, s2): a non-zero-mean
// output with an interaction, the case that shows why outputs are centred before the Saltelli
// 2010 first-order estimator. V1 = mu2^2 s1^2, V2 = mu1^2 s2^2, V12 = s1^2 s2^2,
// mean mu1 mu2. Spec 3.3: x1 ~ N(1, 1), x2 ~ N(2, 1) -> V = 6, S = (2/3, 1/6), ST = (5/6, 1/3).
UqModel product_model();
ExactIndices product_indices(double mu1, double s1, double mu2, double s2);

// The exact-PCE oracle f = xi1 + xi2^2 + xi1 xi3, xi_i ~ U(-1, 1): a degree-2 Legendre expansion
// represents it exactly. With E[xi^2] = 1/3, E[xi^4] = 1/5: mean 1/3, V1 = 1/3,
// V2 = 4/45, V13 = 1/9, V = 8/15.
UqModel pce_oracle_model();
ExactIndices pce_oracle_indices();

}  // namespace apsis::compute
