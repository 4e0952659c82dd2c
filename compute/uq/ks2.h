// compute/uq/ks2.h: the two-sample Kolmogorov-Smirnov test (Smirnov 1939/1948) used by Monte
// Carlo filtering (../shared/specs/uq-mav.md 2.5, oracles in 3.4): the statistic, its exact
// p-value by lattice-path counting (Hodges 1957), the asymptotic Kolmogorov law plain and with
// Stephens' (1970) correction, critical values and Holm's (1979) step-down adjustment.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace apsis::compute {

// D = sup_t |F_a(t) - F_b(t)| by a merge of the sorted samples; at each distinct value both
// pointers move past all equal values before the difference is taken, so ties between and
// within samples are handled. Both samples must be non-empty and free of NaN
// (std::invalid_argument) [-].
double ks2_statistic(std::vector<double> a, std::vector<double> b);

// Exact P(D_{n,m} >= d) under H0 (continuous common distribution) [-]: a dynamic programme over
// the (n+1) x (m+1) lattice of merge orders counts, as fractions of C(i+j, i), the paths that
// stay strictly inside |i/n - j/m| < d, and sums the probability of each path's first exit
// (positive terms only, so small p keep their relative accuracy). d is compared on the lattice
// of multiples of 1/lcm(n, m), with d within 1e-9 of a multiple taken as that multiple (a D
// computed from data is one). Cost O(n m) time, O(m) memory.
double ks2_pvalue_exact(int n, int m, double d);

// Kolmogorov's limiting survival function Q_KS(lambda) = 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2
// lambda^2) for lambda >= 1, and for lambda < 1 the equivalent theta-function form
// 1 - sqrt(2 pi)/lambda sum_{k>=1} exp(-(2k-1)^2 pi^2/(8 lambda^2)), which converges fast there
// (both to 1e-16) [-]. Q_KS(lambda <= 0) = 1.
double kolmogorov_q(double lambda);

// Asymptotic p-value Q_KS(lambda): lambda = sqrt(n_e) d with n_e = n m/(n + m) (Smirnov), or
// with `stephens`, lambda = (sqrt(n_e) + 0.12 + 0.11/sqrt(n_e)) d (Stephens 1970; Press et al.,
// Numerical Recipes, probks) [-].
double ks2_pvalue_asymptotic(int n, int m, double d, bool stephens);

enum class Ks2Method {
  Auto,  // Exact when n m <= 1e6, else Stephens
  Exact,
  Asymptotic,  // plain Smirnov lambda
  Stephens,
};
std::string ks2_method_name(Ks2Method m);  // "auto", "exact", "asymptotic", "stephens"

struct Ks2Result {
  double d = 0;                         // statistic [-]
  double p = 1;                         // P(D >= d) under H0 [-]
  Ks2Method method = Ks2Method::Exact;  // the method used (never Auto)
  int n = 0, m = 0;
};

// Auto resolved for sizes n and m (the other methods are returned unchanged).
Ks2Method ks2_resolve_method(int n, int m, Ks2Method method);

// The p-value of d for samples of sizes n and m by `method` (Auto resolved as above).
Ks2Result ks2_pvalue(int n, int m, double d, Ks2Method method = Ks2Method::Auto);

// Statistic and p-value of two samples.
Ks2Result ks2_test(const std::vector<double>& a, const std::vector<double>& b,
                   Ks2Method method = Ks2Method::Auto);

// c(alpha) = sqrt(-ln(alpha/2)/2), the asymptotic two-sided critical value of sqrt(n_e) D [-].
double ks_c_alpha(double alpha);

// Reject H0 at level alpha when D > c(alpha) sqrt((n + m)/(n m)) [-].
double ks2_critical_value(int n, int m, double alpha);

// Holm-Bonferroni adjusted p-values in the input order: with p sorted ascending p_(1..k),
// adj_(i) = max_{j <= i} min(1, (k - j + 1) p_(j)); reject H_i at family-wise level alpha when
// adj_i <= alpha (Holm 1979). Ties keep their input order.
std::vector<double> holm_adjust(const std::vector<double>& p);

// {"d", "p", "method", "n", "m"}.
nlohmann::json to_json(const Ks2Result& r);

}  // namespace apsis::compute
