#include "compute/stats/kolmogorov.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "compute/core/input_error.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_n(int n) {
  if (n < 1)
    throw InputError("kolmogorov: the sample size n must be >= 1, got " + std::to_string(n));
}

// A matrix with a separate power-of-two exponent: value = m * 2^e. Rescaling by a power of two
// is exact, so the exponent costs no accuracy (MTW use powers of ten; base 2 is the same idea).
struct ScaledMatrix {
  Eigen::MatrixXd m;
  long e = 0;
  void normalise() {
    const double big = m.cwiseAbs().maxCoeff();
    if (big > 0 && std::isfinite(big)) {
      int ex = 0;
      std::frexp(big, &ex);
      m *= std::ldexp(1.0, -ex);
      e += ex;
    }
  }
};

ScaledMatrix multiply(const ScaledMatrix& a, const ScaledMatrix& b) {
  ScaledMatrix c;
  c.m.noalias() = a.m * b.m;
  c.e = a.e + b.e;
  c.normalise();
  return c;
}

// n!/n^n (2t - 1)^n for 1/2 < t = n d <= 1, in log form for large n.
double ruben_gambino(int n, double t) {
  const double lg =
      std::lgamma(n + 1.0) - n * std::log(static_cast<double>(n)) + n * std::log(2 * t - 1);
  if (n <= 140) {
    double p = 1;
    for (int i = 1; i <= n; ++i) p *= i * (2 * t - 1) / n;
    return p;
  }
  return std::exp(lg);
}

// Pelz and Good (1976): K0 + K1/sqrt(n) + K2/n + K3/n^1.5 with theta-function forms of the
// Li-Chien/Korolyuk terms that converge for small z = sqrt(n) d (as Simard and L'Ecuyer and
// SciPy write them). Returns the CDF.
double pelz_good(int n, double d) {
  const double z = std::sqrt(static_cast<double>(n)) * d;
  const double z2 = z * z, z3 = z2 * z, z4 = z2 * z2, z6 = z4 * z2;
  const double pi2 = kPi * kPi, pi4 = pi2 * pi2, pi6 = pi4 * pi2;
  const double qlog = -pi2 / 8 / z2;
  if (qlog < -745) return 0.0;
  double q = std::exp(qlog);
  const double k1a = -z2, k1b = pi2 / 4;
  const double k2a = 6 * z6 + 2 * z4, k2b = (2 * z4 - 5 * z2) * pi2 / 4,
               k2c = pi4 * (1 - 2 * z2) / 16;
  const double k3d = pi6 * (5 - 30 * z2) / 64, k3c = pi4 * (-60 * z2 + 212 * z4) / 16,
               k3b = pi2 * (135 * z4 - 96 * z6) / 4, k3a = -30 * z6 - 90 * z4 * z4;
  double k0 = 0, k1 = 0, k2 = 0, k3 = 0;
  const int maxk = static_cast<int>(std::ceil(16 * z / kPi));
  for (int k = maxk; k >= 1; --k) {  // sum over odd m = 2k - 1 of c(m) q^(m^2), by Horner
    const double m = 2.0 * k - 1, m2 = m * m, m4 = m2 * m2, m6 = m4 * m2;
    const double qp = std::pow(q, 8.0 * k);
    k0 = k0 * qp + 1;
    k1 = k1 * qp + (k1a + k1b * m2);
    k2 = k2 * qp + (k2a + k2b * m2 + k2c * m4);
    k3 = k3 * qp + (k3a + k3b * m2 + k3c * m4 + k3d * m6);
  }
  const double s2pi = std::sqrt(2 * kPi);
  k0 *= q * s2pi / z;
  k1 *= q * s2pi / (6 * z4);
  k2 *= q * s2pi / (72 * z4 * z3);
  k3 *= q * s2pi / (6480 * z6 * z4);
  q = std::exp(-pi2 / 2 / z2);
  double e2 = 0, e3 = 0;
  const double s3z = std::sqrt(3.0) * z;
  for (int k = maxk; k >= 1; --k) {
    const double kk = static_cast<double>(k) * k, qk = std::pow(q, kk), kp = kPi * k;
    e2 += kk * qk;
    e3 += (s3z + kp) * (s3z - kp) * kk * qk;
  }
  k2 += e2 * pi2 * s2pi / (-36 * z3);
  k3 += e3 * pi2 * s2pi / (216 * z6);
  const double sn = std::sqrt(static_cast<double>(n));
  return k0 + k1 / sn + k2 / n + k3 / (n * sn);
}

enum class Region { zero, ruben_gambino, smirnov, mtw, pelz_good, one };

Region region(int n, double d) {
  if (!(d > 0)) return Region::zero;
  if (d >= 1) return Region::one;
  const double t = n * d;
  if (t <= 0.5) return Region::zero;
  if (t <= 1) return Region::ruben_gambino;
  if (t >= n - 1 || d >= 0.5 || t * d >= 4) return Region::smirnov;
  if (std::floor(t) < 64) return Region::mtw;
  return Region::pelz_good;
}

}  // namespace

double kolmogorov_cdf_mtw(int n, double d) {
  check_n(n);
  if (!(d > 0)) return 0;
  if (d >= 1) return 1;
  const int k = static_cast<int>(std::floor(n * d)) + 1;
  const int m = 2 * k - 1;
  const double h = k - n * d;
  ScaledMatrix hm;
  hm.m.resize(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) hm.m(i, j) = i - j + 1 >= 0 ? 1.0 : 0.0;
  for (int i = 0; i < m; ++i) {
    hm.m(i, 0) -= std::pow(h, i + 1);
    hm.m(m - 1, i) -= std::pow(h, m - i);
  }
  if (2 * h - 1 > 0) hm.m(m - 1, 0) += std::pow(2 * h - 1, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      if (i - j + 1 > 0) hm.m(i, j) /= std::tgamma(i - j + 2.0);  // (i - j + 1)!
  hm.normalise();
  // H^n by repeated squaring.
  ScaledMatrix result, base = hm;
  bool have = false;
  for (unsigned p = static_cast<unsigned>(n); p > 0; p >>= 1) {
    if (p & 1u) {
      result = have ? multiply(result, base) : base;
      have = true;
    }
    if (p > 1) base = multiply(base, base);
  }
  // (n!/n^n) H^n[k-1][k-1], the factor applied one i/n at a time with the exponent kept apart.
  double s = result.m(k - 1, k - 1);
  long e = result.e;
  for (int i = 1; i <= n; ++i) {
    s = s * i / n;
    int ex = 0;
    s = std::frexp(s, &ex);
    e += ex;
  }
  const double v = std::ldexp(s, static_cast<int>(std::clamp<long>(e, -2000, 2000)));
  return std::clamp(v, 0.0, 1.0);
}

double smirnov_sf(int n, double d) {
  check_n(n);
  if (!(d > 0)) return 1;
  if (d >= 1) return 0;
  // d sum_{j=0}^{floor(n(1-d))} C(n, j) (1 - d - j/n)^(n-j) (d + j/n)^(j-1), all terms >= 0.
  const int jmax = static_cast<int>(std::floor(n * (1 - d)));
  double sum = 0;
  if (n <= 140) {
    double c = 1;  // C(n, j), exact in double up to C(140, 70) ~ 9e40 within a few ulps
    for (int j = 0; j <= jmax; ++j) {
      const double a = 1 - d - static_cast<double>(j) / n;
      if (a > 0) sum += c * std::pow(a, n - j) * std::pow(d + static_cast<double>(j) / n, j - 1);
      c = c * (n - j) / (j + 1);
    }
    return std::clamp(d * sum, 0.0, 1.0);
  }
  const double lgn = std::lgamma(n + 1.0);
  for (int j = 0; j <= jmax; ++j) {
    const double a = 1 - d - static_cast<double>(j) / n;
    if (!(a > 0)) continue;
    const double lt = lgn - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                      (n - j) * std::log(a) + (j - 1) * std::log(d + static_cast<double>(j) / n);
    sum += std::exp(lt);
  }
  return std::clamp(d * sum, 0.0, 1.0);
}

double kolmogorov_cdf(int n, double d) {
  check_n(n);
  switch (region(n, d)) {
    case Region::zero:
      return 0;
    case Region::one:
      return 1;
    case Region::ruben_gambino:
      return ruben_gambino(n, n * d);
    case Region::smirnov: {
      if (n * d >= n - 1) return 1 - 2 * std::pow(1 - d, n);
      return std::clamp(1 - 2 * smirnov_sf(n, d), 0.0, 1.0);
    }
    case Region::mtw:
      return kolmogorov_cdf_mtw(n, d);
    case Region::pelz_good:
      return std::clamp(pelz_good(n, d), 0.0, 1.0);
  }
  return 0;
}

double kolmogorov_pvalue(int n, double d) {
  check_n(n);
  switch (region(n, d)) {
    case Region::zero:
      return 1;
    case Region::one:
      return 0;
    case Region::ruben_gambino:
      return 1 - ruben_gambino(n, n * d);
    case Region::smirnov: {
      if (n * d >= n - 1) return std::min(1.0, 2 * std::pow(1 - d, n));
      return std::min(1.0, 2 * smirnov_sf(n, d));
    }
    case Region::mtw:
      return std::clamp(1 - kolmogorov_cdf_mtw(n, d), 0.0, 1.0);
    case Region::pelz_good:
      return std::clamp(1 - pelz_good(n, d), 0.0, 1.0);
  }
  return 1;
}

double kolmogorov_critical_value(int n, double alpha) {
  check_n(n);
  if (!(alpha > 0 && alpha < 1)) {
    throw InputError("kolmogorov: the level alpha must be in (0, 1), got " + std::to_string(alpha));
  }
  // p(d) decreases continuously from 1 at d = 1/(2n) to 0 at d = 1.
  const auto f = [&](double d) { return kolmogorov_pvalue(n, d) - alpha; };
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, 0.5 / n, 1.0, 1 - alpha, -alpha, boost::math::tools::eps_tolerance<double>(50), iters);
  return 0.5 * (r.first + r.second);
}

}  // namespace apsis::compute
