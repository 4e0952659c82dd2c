#include "compute/stats/normal.h"

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <limits>

namespace apsis::compute {
namespace {
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // log(sqrt(2 pi))
constexpr double kLogSqrtPi = 0.57236494292470008707;   // log(sqrt(pi))
constexpr double kLog2 = 0.69314718055994530942;
// Boost's erfc in double without its default promotion to long double: the x87 long-double
// series cost 15-20 % of a manoeuvre trade space (perf), and the double evaluation is within
// a few ulp (Boost.Math's error tables), far inside every tolerance that uses it.
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
double erfc_double(double x) { return boost::math::erfc(x, DoublePolicy()); }
}  // namespace

double log_normal_upper_tail(double z) {
  if (std::isnan(z)) return z;
  if (z == std::numeric_limits<double>::infinity()) return -std::numeric_limits<double>::infinity();
  if (z < 0) return std::log1p(-0.5 * erfc_double(-z * kInvSqrt2));
  const double x = z * kInvSqrt2;
  if (x < 25.0) return std::log(0.5 * erfc_double(x));
  // erfc(x) = exp(-x^2) / (x sqrt(pi)) * sum_n (-1)^n (2n-1)!! / (2x^2)^n, asymptotic; at
  // x >= 25 the terms fall below 1e-19 well before they would start to grow again.
  const double inv = 1.0 / (2.0 * x * x);
  double term = 1.0, sum = 1.0;
  for (int n = 1; n < 12; ++n) {
    term *= -(2.0 * n - 1.0) * inv;
    sum += term;
  }
  return -x * x - std::log(x) - kLogSqrtPi + std::log(sum) - kLog2;
}

double log_normal_interval(double u, double v) {
  const double inf = std::numeric_limits<double>::infinity();
  if (std::isnan(u) || std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
  if (!(v > u)) return -inf;
  if (u == -inf && v == inf) return 0.0;
  const double m = 0.5 * (u + v);
  const double h = 0.5 * (v - u);
  if (std::isfinite(h) && h * std::max(std::fabs(m), 1.0) < 0.5) {
    // Narrow interval: P = phi(m) * 2 int_0^h exp(-s^2/2) cosh(m s) ds, a positive integrand
    // (no cancellation); 10-point Gauss-Legendre is exact to ~1e-19 for h (|m| + 1) < 1.
    const double integral = boost::math::quadrature::gauss<double, 10>::integrate(
        [m](double s) { return std::exp(-0.5 * s * s) * std::cosh(m * s); }, 0.0, h);
    return -0.5 * m * m - kLogSqrt2Pi + std::log(2.0 * integral);
  }
  if (u >= 0) {
    // Both in the upper tail: Q(u) - Q(v) = Q(u) (1 - Q(v)/Q(u)); the ratio is at most
    // exp(-0.5) here, so there is no cancellation.
    const double a = log_normal_upper_tail(u);
    const double b = log_normal_upper_tail(v);
    return a + std::log(-std::expm1(b - a));
  }
  if (v <= 0) return log_normal_interval(-v, -u);
  // Straddling zero: two positive erf terms.
  return std::log(0.5 * (std::erf(v * kInvSqrt2) + std::erf(-u * kInvSqrt2)));
}

double erf_difference(double a, double b) {
  if (b >= 0) return std::erfc(b) - std::erfc(a);
  if (a <= 0) return std::erfc(-a) - std::erfc(-b);
  return std::erf(a) - std::erf(b);
}

}  // namespace apsis::compute

namespace apsis::compute {
namespace {
// Horner evaluation of c[0] + c[1] r + ... + c[7] r^7.
double poly7(const double (&c)[8], double r) {
  double s = c[7];
  for (int i = 6; i >= 0; --i) s = s * r + c[i];
  return s;
}
}  // namespace

double normal_cdf(double x) {
  // erfc(z) with z = -x/sqrt2: the rounding of z alone (half an ulp, r) would cost a relative
  // 2 z r of the result, 4e-14 at x = -20, because log erfc has slope -2z out there. The
  // residual r of z (the low part of 1/sqrt2 and an fma) corrects it to first order:
  // erfc(z + r) = erfc(z) - 2/sqrt(pi) exp(-z^2) r.
  constexpr double kInvSqrt2Lo = -4.833646656726457e-17;  // 1/sqrt2 - kInvSqrt2
  constexpr double k2OverSqrtPi = 1.1283791670955126;
  if (!std::isfinite(x)) return std::isnan(x) ? x : (x > 0 ? 1.0 : 0.0);
  const double z = -x * kInvSqrt2;
  const double r = std::fma(-x, kInvSqrt2, -z) - x * kInvSqrt2Lo;
  return 0.5 * (std::erfc(z) - k2OverSqrtPi * std::exp(-z * z) * r);
}

double normal_quantile(double p) {
  // Coefficients of Wichura (1988), AS 241 PPND16, lowest power first.
  static constexpr double a[8] = {3.3871328727963666080e0,  1.3314166789178437745e+2,
                                  1.9715909503065514427e+3, 1.3731693765509461125e+4,
                                  4.5921953931549871457e+4, 6.7265770927008700853e+4,
                                  3.3430575583588128105e+4, 2.5090809287301226727e+3};
  static constexpr double b[8] = {1.0,
                                  4.2313330701600911252e+1,
                                  6.8718700749205790830e+2,
                                  5.3941960214247511077e+3,
                                  2.1213794301586595867e+4,
                                  3.9307895800092710610e+4,
                                  2.8729085735721942674e+4,
                                  5.2264952788528545610e+3};
  static constexpr double c[8] = {1.42343711074968357734e0,  4.63033784615654529590e0,
                                  5.76949722146069140550e0,  3.64784832476320460504e0,
                                  1.27045825245236838258e0,  2.41780725177450611770e-1,
                                  2.27238449892691845833e-2, 7.74545014278341407640e-4};
  static constexpr double d[8] = {1.0,
                                  2.05319162663775882187e0,
                                  1.67638483018380384940e0,
                                  6.89767334985100004550e-1,
                                  1.48103976427480074590e-1,
                                  1.51986665636164571966e-2,
                                  5.47593808499534494600e-4,
                                  1.05075007164441684324e-9};
  static constexpr double e[8] = {6.65790464350110377720e0,  5.46378491116411436990e0,
                                  1.78482653991729133580e0,  2.96560571828504891230e-1,
                                  2.65321895265761230930e-2, 1.24266094738807843860e-3,
                                  2.71155556874348757815e-5, 2.01033439929228813265e-7};
  static constexpr double f[8] = {1.0,
                                  5.99832206555887937690e-1,
                                  1.36929880922735805310e-1,
                                  1.48753612908506148525e-2,
                                  7.86869131145613259100e-4,
                                  1.84631831751005468180e-5,
                                  1.42151175831644588870e-7,
                                  2.04426310338993978564e-15};
  if (!(p >= 0.0 && p <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    // Central region 0.075 <= p <= 0.925: a rational function of r = 0.425^2 - q^2.
    const double r = 0.180625 - q * q;
    return q * poly7(a, r) / poly7(b, r);
  }
  // Tails: a rational function of r = sqrt(-log(min(p, 1 - p))); 1 - p is exact for p > 1/2.
  double r = std::sqrt(-std::log(q < 0 ? p : 1.0 - p));
  double x;
  if (r <= 5.0) {  // down to min(p, 1 - p) ~ 1.4e-11
    r -= 1.6;
    x = poly7(c, r) / poly7(d, r);
  } else {  // the far tail, to the smallest subnormal
    r -= 5.0;
    x = poly7(e, r) / poly7(f, r);
  }
  return q < 0 ? -x : x;
}

}  // namespace apsis::compute
