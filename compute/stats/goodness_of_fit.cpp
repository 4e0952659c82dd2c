#include "compute/stats/goodness_of_fit.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "compute/core/input_error.h"
#include "compute/stats/kolmogorov.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_n(int n) {
  if (n < 1) throw InputError("goodness of fit: the sample size n must be >= 1");
}

boost::math::chi_squared_distribution<double> chi2(double nu) {
  if (!(nu > 0) || !std::isfinite(nu)) {
    throw InputError("chi-square: degrees of freedom must be > 0, got " + std::to_string(nu));
  }
  return boost::math::chi_squared_distribution<double>(nu);
}

double bessel_k(double order, double x) {
  if (x > 700) return 0.0;  // K_v(x) ~ sqrt(pi/2x) e^-x underflows with the e^-x it is used with
  return boost::math::cyl_bessel_k(order, x);
}

// Anderson and Darling (1952) limit of W^2 (Csorgo and Faraway 1996 eq. 1.2/1.3).
double cvm_cdf_inf(double x) {
  if (!(x > 0)) return 0;
  double tot = 0;
  for (int k = 0; k < 200; ++k) {
    const double u =
        std::exp(std::lgamma(k + 0.5) - std::lgamma(k + 1.0)) / (std::pow(kPi, 1.5) * std::sqrt(x));
    const double y = 4.0 * k + 1;
    const double q = y * y / (16 * x);
    const double term = u * std::sqrt(y) * std::exp(-q) * bessel_k(0.25, q);
    tot += term;
    if (std::fabs(term) < 1e-16 * std::max(tot, 1e-300)) break;
  }
  return tot;
}

// psi_1 of Csorgo and Faraway (1996) eq. 1.10 without its V(x)/12 term.
double cvm_psi1_mod(double x) {
  const auto ed2 = [](double y) {
    const double z = y * y / 4;
    return std::exp(-z) * std::pow(y / 2, 1.5) * (bessel_k(0.25, z) + bessel_k(0.75, z)) /
           std::sqrt(kPi);
  };
  const auto ed3 = [](double y) {
    const double z = y * y / 4;
    return std::exp(-z) / std::sqrt(kPi) * std::pow(y / 2, 2.5) *
           (2 * bessel_k(0.25, z) + 3 * bessel_k(0.75, z) - bessel_k(1.25, z));
  };
  double tot = 0;
  const double sx = 2 * std::sqrt(x), y1 = std::pow(x, 0.75), y2 = std::pow(x, 1.25);
  for (int k = 0; k < 200; ++k) {
    const double m = 2.0 * k + 1;
    // Gamma(k + 1/2) / Gamma(k + 1) and Gamma(k + 3/2) / Gamma(k + 1) in log form.
    const double g1 = std::exp(std::lgamma(k + 0.5) - std::lgamma(k + 1.0));
    const double g3 = std::exp(std::lgamma(k + 1.5) - std::lgamma(k + 1.0));
    const double e1 = m * g1 * ed2((4.0 * k + 3) / sx) / (9 * y1);
    const double e2 = g1 * ed3((4.0 * k + 1) / sx) / (72 * y2);
    const double e3 = 2 * (m + 2) * g3 * ed3((4.0 * k + 5) / sx) / (12 * y2);
    const double e4 = 7 * m * g1 * ed2((4.0 * k + 1) / sx) / (144 * y1);
    const double e5 = 7 * m * g1 * ed2((4.0 * k + 5) / sx) / (144 * y1);
    const double term = -(e1 + e2 + e3 + e4 + e5) / kPi;
    tot += term;
    if (std::fabs(term) < 1e-16 * std::max(std::fabs(tot), 1e-300)) break;
  }
  return tot;
}

// Marsaglia and Marsaglia (2004): the A^2 limit, as (cdf, upper tail) without cancellation.
void ad_inf(double z, double& cdf, double& sf) {
  if (!(z > 0)) {
    cdf = 0;
    sf = 1;
    return;
  }
  if (z < 2) {
    cdf =
        std::exp(-1.2337141 / z) / std::sqrt(z) *
        (2.00012 + (.247105 - (.0649821 - (.0347962 - (.011672 - .00168691 * z) * z) * z) * z) * z);
    sf = 1 - cdf;
    return;
  }
  const double e = std::exp(
      1.0776 - (2.30695 - (.43424 - (.082433 - (.008056 - .0003146 * z) * z) * z) * z) * z);
  cdf = std::exp(-e);
  sf = -std::expm1(-e);
}

// Their correction for n samples at limit probability x = ADinf(z).
double ad_errfix(int n, double x) {
  if (x > .8) {
    // Their g3 fit does not vanish at x = 1 (g3(1) = -6e-4, where both distributions are 1),
    // which would add ~1e-4 / n to p-values near 0; a linear term that is zero at x = 0.8
    // (where this branch meets the next) removes that residual.
    const auto g3 = [](double t) {
      return -130.2137 +
             (745.2337 - (1705.091 - (1950.646 - (1116.360 - 255.7844 * t) * t) * t) * t) * t;
    };
    return (g3(x) - g3(1.0) * (x - .8) / .2) / n;
  }
  const double c = .01265 + .1757 / n;
  if (x < c) {
    double t = x / c;
    t = std::sqrt(t) * (1. - t) * (49 * t - 102);
    return t * (.0037 / (static_cast<double>(n) * n) + .00078 / n + .00006) / n;
  }
  double t = (x - c) / (.8 - c);
  t = -.00022633 +
      (1.59763 + (-.29603 + (-1.51423 + (1.84052 + (-.92301 + .26516 * t) * t) * t) * t) * t) * t;
  return t * (.04213 / n + .01365 / (static_cast<double>(n) * n)) / n;
}

}  // namespace

const char* edf_statistic_name(EdfStatistic s) {
  switch (s) {
    case EdfStatistic::ks:
      return "ks";
    case EdfStatistic::cvm:
      return "cvm";
    case EdfStatistic::ad:
      return "ad";
  }
  return "?";
}

std::optional<EdfStatistic> parse_edf_statistic(const std::string& s) {
  if (s == "ks") return EdfStatistic::ks;
  if (s == "cvm") return EdfStatistic::cvm;
  if (s == "ad") return EdfStatistic::ad;
  return std::nullopt;
}

double chi_squared_cdf(double nu, double x) {
  const auto d = chi2(nu);
  if (!(x > 0)) return 0;
  if (std::isinf(x)) return 1;
  return boost::math::cdf(d, x);
}

double chi_squared_sf(double nu, double x) {
  const auto d = chi2(nu);
  if (!(x > 0)) return 1;
  if (std::isinf(x)) return 0;
  return boost::math::cdf(boost::math::complement(d, x));
}

double chi_squared_quantile(double nu, double p) {
  const auto d = chi2(nu);
  if (!(p >= 0 && p <= 1)) throw InputError("chi-square quantile: p must be in [0, 1]");
  if (p == 0) return 0;
  if (p == 1) return std::numeric_limits<double>::infinity();
  return boost::math::quantile(d, p);
}

double ks_statistic_sorted(const std::vector<double>& u) {
  const double n = static_cast<double>(u.size());
  double d = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    d = std::max(d, std::max((i + 1) / n - u[i], u[i] - i / n));
  }
  return d;
}

double cvm_statistic_sorted(const std::vector<double>& u) {
  const double n = static_cast<double>(u.size());
  double w = 1 / (12 * n);
  for (size_t i = 0; i < u.size(); ++i) {
    const double e = u[i] - (2.0 * i + 1) / (2 * n);
    w += e * e;
  }
  return w;
}

double ad_statistic_sorted(const std::vector<double>& u) {
  const size_t n = u.size();
  double s = 0;
  for (size_t i = 0; i < n; ++i) {
    const double lo = u[i], hi = u[n - 1 - i];
    if (!(lo > 0) || !(hi < 1)) return std::numeric_limits<double>::infinity();
    s += (2.0 * i + 1) * (std::log(lo) + std::log1p(-hi));
  }
  return -static_cast<double>(n) - s / static_cast<double>(n);
}

double edf_statistic_sorted(EdfStatistic s, const std::vector<double>& u) {
  if (u.empty()) throw InputError("goodness of fit: no samples");
  switch (s) {
    case EdfStatistic::ks:
      return ks_statistic_sorted(u);
    case EdfStatistic::cvm:
      return cvm_statistic_sorted(u);
    case EdfStatistic::ad:
      return ad_statistic_sorted(u);
  }
  return 0;
}

double cvm_cdf(int n, double w2) {
  check_n(n);
  if (w2 <= 1.0 / (12 * n)) return 0;
  if (w2 >= n / 3.0) return 1;
  const double v = cvm_cdf_inf(w2) * (1 + 1.0 / (12 * n)) + cvm_psi1_mod(w2) / n;
  return std::clamp(v, 0.0, 1.0);
}

double cvm_pvalue(int n, double w2) { return 1 - cvm_cdf(n, w2); }

double ad_cdf(int n, double a2) {
  check_n(n);
  double cdf, sf;
  ad_inf(a2, cdf, sf);
  if (!(a2 > 0)) return 0;
  return std::clamp(cdf + ad_errfix(n, cdf), 0.0, 1.0);
}

double ad_pvalue(int n, double a2) {
  check_n(n);
  if (std::isinf(a2)) return 0;
  double cdf, sf;
  ad_inf(a2, cdf, sf);
  if (!(a2 > 0)) return 1;
  return std::clamp(sf - ad_errfix(n, cdf), 0.0, 1.0);
}

double edf_pvalue(EdfStatistic s, int n, double statistic) {
  switch (s) {
    case EdfStatistic::ks:
      return kolmogorov_pvalue(n, statistic);
    case EdfStatistic::cvm:
      return cvm_pvalue(n, statistic);
    case EdfStatistic::ad:
      return ad_pvalue(n, statistic);
  }
  return 1;
}

double edf_critical_value(EdfStatistic s, int n, double alpha) {
  check_n(n);
  if (!(alpha > 0 && alpha < 1)) throw InputError("goodness of fit: alpha must be in (0, 1)");
  if (s == EdfStatistic::ks) return kolmogorov_critical_value(n, alpha);
  // p decreases from 1 to 0 over the bracket: [1/(12n), n/3] for W^2; (0, 60] for A^2
  // (ADinf(60) differs from 1 by 1e-26).
  const double lo = s == EdfStatistic::cvm ? 1.0 / (12 * n) : 1e-3;
  const double hi = s == EdfStatistic::cvm ? n / 3.0 : 60.0;
  const auto f = [&](double x) { return edf_pvalue(s, n, x) - alpha; };
  const double flo = f(lo), fhi = f(hi);
  if (!(flo > 0 && fhi < 0)) {
    throw InputError(std::string("goodness of fit: no ") + edf_statistic_name(s) +
                     " critical value for n = " + std::to_string(n) +
                     " at alpha = " + std::to_string(alpha));
  }
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(48), iters);
  return 0.5 * (r.first + r.second);
}

GofResult gof_test(EdfStatistic s, const std::vector<double>& x,
                   const std::function<double(double)>& cdf) {
  if (x.empty()) throw InputError("goodness of fit: no samples");
  std::vector<double> u(x.size());
  for (size_t i = 0; i < x.size(); ++i) u[i] = cdf(x[i]);
  std::sort(u.begin(), u.end());
  GofResult r;
  r.kind = s;
  r.n = static_cast<int>(x.size());
  r.statistic = edf_statistic_sorted(s, u);
  r.p_value = edf_pvalue(s, r.n, r.statistic);
  return r;
}

}  // namespace apsis::compute
