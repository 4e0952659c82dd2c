#include "compute/pc/laas2015.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "compute/core/constants.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr double kE = 2.71828182845904523536;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// ---- double-double arithmetic (hi + lo, |lo| <= ulp(hi)/2), ~106 bits ----------------------
// The error-free transforms need the compiler not to fuse a*b+c on its own: the build is ISO
// C++ (CMAKE_CXX_EXTENSIONS OFF), where GCC's default is -ffp-contract=off.
struct Dd {
  double hi = 0, lo = 0;
};

Dd quick_two_sum(double a, double b) {  // |a| >= |b|
  const double s = a + b;
  return {s, b - (s - a)};
}
Dd two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
Dd two_prod(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}
Dd operator+(Dd a, Dd b) {
  Dd s = two_sum(a.hi, b.hi);
  const Dd t = two_sum(a.lo, b.lo);
  s.lo += t.hi;
  s = quick_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return quick_two_sum(s.hi, s.lo);
}
Dd operator-(Dd a) { return {-a.hi, -a.lo}; }
Dd operator-(Dd a, Dd b) { return a + (-b); }
Dd operator*(Dd a, Dd b) {
  Dd p = two_prod(a.hi, b.hi);
  p.lo += a.hi * b.lo + a.lo * b.hi;
  return quick_two_sum(p.hi, p.lo);
}
Dd operator*(Dd a, double b) {
  Dd p = two_prod(a.hi, b);
  p.lo += a.lo * b;
  return quick_two_sum(p.hi, p.lo);
}
Dd operator/(Dd a, double b) {
  const double q1 = a.hi / b;
  const Dd p = two_prod(q1, b);
  const Dd s = two_sum(a.hi, -p.hi);
  const double q2 = (s.hi + (s.lo - p.lo + a.lo)) / b;
  return quick_two_sum(q1, q2);
}
Dd dd(double a) { return {a, 0}; }
Dd scale2(Dd a, int e) { return {std::ldexp(a.hi, e), std::ldexp(a.lo, e)}; }  // exact

// log(expm1(x)) for x >= 0 without overflow.
double log_expm1(double x) {
  return x < 30 ? std::log(std::expm1(x)) : x + std::log1p(-std::exp(-x));
}

double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == kNegInf) return a;
  return a + std::log1p(std::exp(b - a));
}

}  // namespace

PcResult pc_laas2015_principal(double xm, double ym, double sx, double sy, double hbr,
                               const Laas2015Options& options) {
  PcResult r;
  r.method = "laas2015";
  if (!prepare_principal(xm, ym, sx, sy, hbr, r)) {
    if (r.pc == 0 || r.pc == 1) r.lower_bound = r.upper_bound = r.pc;
    return r;
  }
  const double acc = options.abs_accuracy;
  const int max_terms = std::max(options.max_terms, 1);

  // The problem in dimensionless form (Serra's p, phi_y, omega_x / p, omega_y / p):
  const double big_p = hbr * hbr / (2 * sx * sx);                             // p R^2
  const double ratio = sx / sy;                                               // <= 1
  const double phi = 1 - ratio * ratio;                                       // in [0, 1)
  const double x_term = xm * xm / (2 * sx * sx);                              // omega_x / p
  const double y_term = 0.5 * (ym * sx / (sy * sy)) * (ym * sx / (sy * sy));  // omega_y / p
  const double omega = 0.5 * phi + x_term + y_term;
  const double q = big_p * (1 + omega);
  const double half_v = x_term + 0.5 * (ym / sy) * (ym / sy);  // dm^2 / 2
  // log(alpha0 / p) = log(e^(-dm^2/2) sigma_x / sigma_y): the prefactor of both bounds.
  const double log_a0_over_p = -half_v + std::log(ratio);

  // Serra's closed-form bounds, in log form (alpha0 underflows from dm ~ 38 on).
  const double log_l0 = log_a0_over_p + std::log(-std::expm1(-big_p));
  const double log_u0 = std::min(0.0, log_a0_over_p - big_p + log_expm1(q) - std::log1p(omega));
  const double l0 = std::exp(log_l0), u0 = std::exp(log_u0);
  r.lower_bound = l0;
  r.upper_bound = u0;
  if (u0 - l0 <= acc) {  // the bounds alone meet the accuracy (Orekit returns their mean)
    set_log_pc(r, log_add(log_l0, log_u0) - kLn2);
    r.terms = 0;  // no series term was needed
    r.abs_error = 0.5 * (u0 - l0);
    // Below the absolute accuracy the mean can be far from Pc in relative terms (the bounds are
    // a factor ~e^(p R^2 Omega) apart): say so when they are more than 1 % apart.
    if (log_u0 - log_l0 > 0.01) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "Pc is below the %.3g absolute accuracy, so (Orekit's rule) the mean "
                    "of Serra's bounds is returned without the series; the bounds are a factor "
                    "%.3g apart",
                    acc, std::exp(std::min(log_u0 - log_l0, 700.0)));
      r.warnings.push_back(buf);
    }
    return r;
  }

  // Orekit's number of terms.
  const double eq = kE * q;
  const int n1 = eq < 1e9 ? 2 * static_cast<int>(std::ceil(eq)) : std::numeric_limits<int>::max();
  const double log2_n2 = (log_a0_over_p + big_p * omega - std::log(acc) -
                          0.5 * std::log(2 * kPi * static_cast<double>(n1)) - std::log1p(omega)) /
                         kLn2;
  const int n2 =
      log2_n2 < 1e9 ? static_cast<int>(std::ceil(log2_n2)) : std::numeric_limits<int>::max();
  const int wanted = std::max(n1, n2) - 1;
  const int n = std::max(1, std::min(wanted, max_terms));
  r.terms = n;

  // Coefficients in double-double from the rounded parameters: rounding the parameters is a
  // harmless perturbation of the problem, but rounding these derived coefficients would feed
  // the recurrence's growing parasitic solutions at every step.
  const Dd p1 = dd(big_p), p2 = p1 * p1, p3 = p2 * p1, p4 = p3 * p1;
  const Dd ph = dd(phi), ph2 = ph * ph, xt = dd(x_term), yt = dd(y_term);
  const Dd r0 = dd(1) + ph * 0.5;  // 1 + phi/2
  const Dd a = r0 + xt + yt;       // p R^2 a = R^2 (p r0 + omega_x + omega_y)
  const Dd a1 = p1 * a;
  const Dd a2 = p2 * (dd(1) + ph2 * 0.5 + ph * yt * 2.0);
  const Dd b1 = p1 * (ph * 2.0 + dd(1));  // per-k part of the c_{k+3} factor
  const Dd b2k = p2 * ph * r0 * 2.0;      // c_{k+2}: b2k (k + 2.5) + b20
  const Dd b20 = p2 * (ph * (xt * 2.0 + dd(1.5)) + xt + yt);
  const Dd b3k = p3 * ph2;  // c_{k+1}: b3k (k + 2.5) + b30
  const Dd b30 = p3 * ph * xt * r0 * 2.0;
  const Dd b4 = p4 * ph2 * xt;  // c_k

  // c_k / (alpha0 R^2), k = 0..3, in closed form.
  Dd c[4];
  c[0] = dd(1);
  c[1] = a1 * 0.5;
  c[2] = (a1 * a1 + a2) / 12.0;
  c[3] = (a1 * (a1 * a1 + a2 * 3.0) + p3 * (dd(1) + ph2 * ph * 0.5 + ph2 * yt * 3.0) * 2.0) / 144.0;

  // Sum with exact power-of-two rescaling (the terms grow like e^(p R^2) before they fall).
  constexpr int kRescale = 600;
  const double kRescaleAt = std::ldexp(1.0, kRescale);
  int scale = 0;  // the true sum is sum * 2^scale
  Dd sum;
  for (int i = 0; i < std::min(n, 4); ++i) sum = sum + c[i];
  Dd last = c[std::min(n, 4) - 1], before = std::min(n, 4) >= 2 ? c[std::min(n, 4) - 2] : Dd{};
  for (int k = 0; k + 4 < n; ++k) {
    if (sum.hi > kRescaleAt) {
      for (Dd& ci : c) ci = scale2(ci, -kRescale);
      sum = scale2(sum, -kRescale);
      scale += kRescale;
    }
    const double k2 = k + 2.0, k3 = k + 3.0, k4 = k + 4.0, k5 = k + 5.0, kh = k + 2.5;
    Dd t = c[3] * (a1 + b1 * k3);
    t = t - c[2] * ((b2k * kh + b20) / k4);
    t = t + c[1] * ((b3k * kh + b30) / (k4 * k3));
    t = t - c[0] * (b4 / (k4 * k3 * k2));
    t = t / (k4 * k5);
    c[0] = c[1];
    c[1] = c[2];
    c[2] = c[3];
    c[3] = t;
    sum = sum + t;
    before = c[2];
    last = t;
  }
  const double sum_d = sum.hi + sum.lo;
  if (!(sum_d > 0) || !std::isfinite(sum_d)) {
    r.pc = std::numeric_limits<double>::quiet_NaN();
    r.log10_pc = r.pc;
    r.warnings.push_back("Laas2015 series broke down (non-positive or non-finite sum)");
    return r;
  }
  const double log_prefactor = std::log(hbr * hbr / (2 * sx * sy)) - half_v - big_p;
  const double log_sum = std::log(sum_d) + scale * kLn2;
  const double log_pc = log_prefactor + log_sum;

  // Truncation: Serra's rigorous tail bound, and the geometric tail of the last two terms
  // (an estimate, usually orders of magnitude tighter) when they are falling.
  const double log_bound =
      log_a0_over_p + big_p * omega + log_gamma_p(n + 1.0, q) - std::log1p(omega);
  double log_tail = log_bound;
  const double last_d = last.hi + last.lo, before_d = before.hi + before.lo;
  if (n > 4 && before_d > 0 && last_d > 0 && last_d < before_d) {
    const double rho = last_d / before_d;
    const double log_geometric =
        log_prefactor + std::log(last_d) + scale * kLn2 + std::log(rho / (1 - rho));
    log_tail = std::min(log_tail, log_geometric);
  }
  // The partial sum is a lower bound of Pc (positive terms). Cut short by the term cap (p R^2
  // beyond ~3e4: the terms peak near k ~ p R^2), it can fall below Serra's l0, which is then the
  // better value; either way Pc lies below min(u0, sum + tail).
  const bool below_l0 = log_pc < log_l0;
  set_log_pc(r, below_l0 ? log_l0 : log_pc);
  const double tail = std::min(std::exp(log_tail), std::max(u0 - r.pc, 0.0));
  // Rounding: the double-double recurrence is far below this; what is left is the log-form
  // assembly, ~eps times the size of the logs added.
  const double rounding =
      r.pc * 4 * kEps * (1 + std::fabs(log_prefactor) + std::fabs(log_sum) + half_v + big_p);
  r.abs_error = tail + rounding;
  if (n < wanted && tail > acc) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "laas2015 stopped at its %d-term cap before the %.3g absolute accuracy; the "
                  "truncation is estimated at %.3g (%.2g relative)%s",
                  max_terms, acc, tail, r.pc > 0 ? tail / r.pc : 0.0,
                  below_l0 ? "; the partial sum fell below Serra's lower bound l0, which is "
                             "returned instead"
                           : "");
    r.warnings.push_back(buf);
  }
  return r;
}

PcResult pc_laas2015(const EncounterPlane& plane, double hbr, const Laas2015Options& options) {
  return pc_in_principal_axes(plane, hbr, "laas2015",
                              [&](double xm, double ym, double sx, double sy, double h) {
                                return pc_laas2015_principal(xm, ym, sx, sy, h, options);
                              });
}

std::unique_ptr<PcMethod> make_laas2015_method() {
  return std::make_unique<FunctionPcMethod>(
      "laas2015",
      "2-D Pc, Serra et al. (LAAS 2015) positive series with guaranteed bounds, Orekit's "
      "defaults (1e-30 absolute, at most 37000 terms)",
      [](const EncounterPlane& plane, double hbr) { return pc_laas2015(plane, hbr); });
}

}  // namespace apsis::compute
