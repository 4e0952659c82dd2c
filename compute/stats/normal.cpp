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
}  // namespace

double log_normal_upper_tail(double z) {
  if (std::isnan(z)) return z;
  if (z == std::numeric_limits<double>::infinity()) return -std::numeric_limits<double>::infinity();
  if (z < 0) return std::log1p(-0.5 * boost::math::erfc(-z * kInvSqrt2));
  const double x = z * kInvSqrt2;
  if (x < 25.0) return std::log(0.5 * boost::math::erfc(x));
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
