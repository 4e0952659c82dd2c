// compute/stats/goodness_of_fit.h: one-sample EDF goodness-of-fit statistics against a fully
// specified continuous CDF (Kolmogorov-Smirnov D, Cramer-von Mises W^2, Anderson-Darling A^2)
// with their p-values and critical values, and the chi-square(nu) distribution (Boost.Math).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace apsis::compute {

// The EDF statistic a test uses.
enum class EdfStatistic { ks, cvm, ad };
const char* edf_statistic_name(EdfStatistic s);  // "ks", "cvm", "ad"
std::optional<EdfStatistic> parse_edf_statistic(const std::string& s);

// chi-square(nu) distribution, nu > 0 [-] (Boost.Math; the upper tail without cancellation).
double chi_squared_cdf(double nu, double x);
double chi_squared_sf(double nu, double x);
double chi_squared_quantile(double nu, double p);  // 0 <= p <= 1 (p = 1 gives +infinity)

// The statistics of probability-integral-transformed values u_i = F(x_i) in [0, 1], sorted
// ascending (n = u.size() >= 1):
//  D   = max_i max(i/n - u_(i), u_(i) - (i-1)/n);
//  W^2 = 1/(12 n) + sum_i (u_(i) - (2i-1)/(2n))^2;
//  A^2 = -n - (1/n) sum_i (2i-1) [ln u_(i) + ln(1 - u_(n+1-i))]  (+infinity if some u is 0 or 1).
double ks_statistic_sorted(const std::vector<double>& u_sorted);
double cvm_statistic_sorted(const std::vector<double>& u_sorted);
double ad_statistic_sorted(const std::vector<double>& u_sorted);
double edf_statistic_sorted(EdfStatistic s, const std::vector<double>& u_sorted);

// Cramer-von Mises W^2 null distribution for sample size n: Csorgo and Faraway (1996) eq. 1.8
// (the Anderson-Darling 1952 limit with its 1/n correction, Bessel-K series to 1e-15), 0 below
// the support [1/(12n), n/3] and 1 above it. SciPy's cramervonmises uses the same expansion.
// The p-value is 1 - cdf, so it is only accurate to ~1e-7 absolute (the O(1/n^2) remainder).
double cvm_cdf(int n, double w2);
double cvm_pvalue(int n, double w2);
// Anderson-Darling A^2 null distribution for sample size n: Marsaglia and Marsaglia (2004),
// their short form of the limit ADinf plus their finite-n correction errfix, with the
// correction's upper branch made to vanish at probability 1 (see the source). Measured: the
// limit within 2e-5 absolute of an Imhof inversion of the exact limit law, and the p-value
// within 4 standard errors of a 10^6-sample Monte Carlo at n = 5..100
// (tests/fixtures/kolmogorov_oracle.json). The upper tail of the limit is taken as
// -expm1(-exp(.)), so p-values near 0 keep their digits.
double ad_cdf(int n, double a2);
double ad_pvalue(int n, double a2);

// p-value and critical value of any of the three for n samples [-]. The critical value solves
// p(c) = alpha (TOMS 748; KS by kolmogorov_critical_value); reject H0 when the statistic > c.
double edf_pvalue(EdfStatistic s, int n, double statistic);
double edf_critical_value(EdfStatistic s, int n, double alpha);

struct GofResult {
  EdfStatistic kind = EdfStatistic::ks;
  int n = 0;
  double statistic = 0;  // D, W^2 or A^2 [-]
  double p_value = 1;    // [-]
};

// The test of samples x against the CDF F (x in any order; F must be continuous).
GofResult gof_test(EdfStatistic s, const std::vector<double>& x,
                   const std::function<double(double)>& cdf);

}  // namespace apsis::compute
