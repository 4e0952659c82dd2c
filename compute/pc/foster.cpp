#include "compute/pc/foster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "compute/conjunction/covariance_repair.h"
#include "compute/pc/principal_plane.h"
#include "compute/core/constants.h"
#include "compute/numerics/quadrature.h"
#include "compute/stats/normal.h"

namespace apsis::compute {
namespace {

constexpr double kLn10 = 2.30258509299404568402;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;

// log of the outer integrand in theta, x = R sin(theta):
// R cos(theta) * N(x; xm, sx) * P(ym - c < Y < ym + c), c = R cos(theta), Y ~ N(0, sy).
struct LogIntegrand {
  double xm, ym, sx, sy, r;
  double operator()(double theta) const {
    const double c = r * std::cos(theta);
    if (!(c > 0)) return -std::numeric_limits<double>::infinity();
    const double x = r * std::sin(theta);
    const double dx = (x - xm) / sx;
    return std::log(c) - 0.5 * dx * dx - std::log(sx) - kLogSqrt2Pi +
           log_normal_interval((ym - c) / sy, (ym + c) / sy);
  }
};

// erf(a) - erf(b), a >= b, through erfc in the tails so that no digits cancel.
double erf_diff(double a, double b) {
  if (b >= 0) return std::erfc(b) - std::erfc(a);
  if (a <= 0) return std::erfc(-a) - std::erfc(-b);
  return std::erf(a) - std::erf(b);
}

// The common case by nested Gauss-Chebyshev rules of the second kind in plain arithmetic, along
// the major axis (x = xm + R t, the sqrt(1 - t^2) of the chord in the weights; the chord across
// the minor axis by an erf difference): 7, then 15, then 31 nodes, each rule reusing the nodes
// of the one before (cos(k pi / 32)). The integrand left is analytic, so the rules converge
// geometrically and the error of the 2n+1-node rule is about the square of the n-node one's:
// accepting when two successive rules agree to 1e-7 leaves the finer one ~1e-13 off. Trusted
// only where no feature can hide between the nodes: the major-axis sigma at least a quarter of
// the radius, the disk within 4 sigma of the major axis (CARA's test for its GC-64), no
// underflow. About 15 evaluations in the common case; false sends the case to the adaptive path.
bool foster_fast(double xm_minor, double ym_major, double sx, double sy, double r, PcResult& out) {
  const double X = std::fabs(ym_major), sX = sy;  // integration axis: the major one
  const double Z = std::fabs(xm_minor), sZ = sx;  // across the chord: the minor one
  if (sX < 0.25 * r) return false;
  const double xlo = X - r, xhi = X + r;
  if (!(xlo > -4 * sX && xhi < std::max(xlo, 0.0) + 4 * sX)) return false;
  // Underflow: the Gaussian factor at the disk's nearest point must stay representable.
  const double nearest = std::max(0.0, X - r) / sX;
  if (nearest > 30) return false;

  constexpr int kNodes = 31;  // cos(k pi / 32), k = 1..31
  static const auto nodes = [] {
    std::array<std::pair<double, double>, kNodes + 1> t{};  // (x, y = sqrt(1 - x^2))
    for (int k = 1; k <= kNodes; ++k) {
      t[k] = {std::cos(k * kPi / (kNodes + 1)), std::sin(k * kPi / (kNodes + 1))};
    }
    return t;
  }();
  const double inv_dx = 0.70710678118654752440 / sX, inv_dz = 0.70710678118654752440 / sZ;
  std::array<double, kNodes + 1> f{};  // integrand / y at node k, times y (the weight's y)
  auto eval = [&](int k) {
    const double x = (X + r * nodes[k].first) * inv_dx;
    const double h = r * nodes[k].second;
    f[k] = nodes[k].second * std::exp(-x * x) * erf_diff((Z + h) * inv_dz, (Z - h) * inv_dz);
  };
  // Rule with n = 2^m - 1 nodes uses k multiple of 32 / (n + 1); its weight is pi / (n + 1).
  auto rule = [&](int stride) {
    double sum = 0;
    for (int k = stride; k <= kNodes; k += stride) sum += f[k];
    return sum * kPi / (kNodes + 1) * stride;
  };
  const double scale = r / sX / std::sqrt(8.0 * kPi);
  for (int k = 4; k <= kNodes; k += 4) eval(k);
  double coarse = rule(4) * scale;
  for (int k = 2; k <= kNodes; k += 4) eval(k);
  double fine = rule(2) * scale;
  int used = 15;
  if (!(std::fabs(fine - coarse) <= 1e-7 * fine)) {
    for (int k = 1; k <= kNodes; k += 2) eval(k);
    coarse = fine;
    fine = rule(1) * scale;
    used = 31;
    if (!(std::fabs(fine - coarse) <= 1e-7 * fine)) return false;
  }
  if (!(fine > 1e-280) || !std::isfinite(fine)) return false;
  out.pc = std::min(fine, 1.0);
  out.log10_pc = std::log10(out.pc);
  // The finer rule's error is about the square of the coarser one's (relative).
  const double d = std::fabs(fine - coarse) / fine;
  // Floor: the rounding of the erf differences in the tails, ~1e-13 relative (measured against
  // the 40-digit oracle: worst 2.5e-13).
  out.abs_error = fine * std::max(d * d, 1e-13);
  out.terms = used;
  return true;
}

PcResult finish(PcResult r, double log_pc, double abs_err) {
  r.log10_pc = log_pc / kLn10;
  r.pc = std::exp(log_pc);
  r.abs_error = abs_err;
  return r;
}

}  // namespace

PcResult pc_foster_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcResult res;
  res.method = "foster";
  if (!(hbr > 0)) {  // HBR = 0 (or negative, CARA sets it to 0): no area, no collision
    res.pc = 0;
    res.log10_pc = -std::numeric_limits<double>::infinity();
    return res;
  }
  if (std::isinf(hbr)) {
    res.pc = 1;
    return res;
  }
  if (foster_fast(xm, ym, sx, sy, hbr, res)) return res;
  const double pi = kPi;
  const LogIntegrand g{xm, ym, sx, sy, hbr};
  const double lo = -0.5 * pi, hi = 0.5 * pi;

  // 1. Locate the peak of the (unimodal: the integrand in x is log-concave by Prekopa) log
  // integrand: a coarse grid plus the Gaussian's own peak, then golden-section refinement.
  constexpr int kGrid = 33;
  double best_t = 0, best_g = -std::numeric_limits<double>::infinity();
  int best_k = -1;
  double grid[kGrid + 1];
  for (int k = 0; k < kGrid; ++k) grid[k] = lo + pi * (k + 0.5) / kGrid;
  grid[kGrid] = std::asin(std::clamp(xm / hbr, -1.0 + 1e-15, 1.0 - 1e-15));
  std::sort(grid, grid + kGrid + 1);
  for (int k = 0; k <= kGrid; ++k) {
    const double v = g(grid[k]);
    if (v > best_g) {
      best_g = v;
      best_t = grid[k];
      best_k = k;
    }
  }
  if (!std::isfinite(best_g)) {
    // Only possible when every probability underflows even in log form (impossible for finite
    // inputs) or the inputs are NaN.
    res.pc = std::numeric_limits<double>::quiet_NaN();
    res.log10_pc = res.pc;
    return res;
  }
  double a = best_k > 0 ? grid[best_k - 1] : lo;
  double b = best_k < kGrid ? grid[best_k + 1] : hi;
  {
    const double gr = 0.61803398874989484820;
    double c = b - gr * (b - a), d = a + gr * (b - a);
    double gc = g(c), gd = g(d);
    for (int it = 0; it < 80 && (b - a) > 1e-10; ++it) {
      if (gc > gd) {
        b = d;
        d = c;
        gd = gc;
        c = b - gr * (b - a);
        gc = g(c);
      } else {
        a = c;
        c = d;
        gc = gd;
        d = a + gr * (b - a);
        gd = g(d);
      }
    }
    const double t = 0.5 * (a + b), gt = g(t);
    if (gt > best_g) {
      best_g = gt;
      best_t = t;
    }
  }

  // 2. Half-widths where the integrand falls by e^-1 on each side (bisection), which sets the
  // scale of the breakpoints for the adaptive quadrature.
  auto width = [&](double edge) {
    double inside = best_t, outside = edge;
    if (g(outside) > best_g - 1.0) return std::fabs(edge - best_t);
    // A breakpoint need not be exact: 1 % of the half-width is plenty.
    for (int it = 0; it < 60 && std::fabs(outside - inside) > 0.01 * std::fabs(inside - best_t) + 1e-15;
         ++it) {
      const double mid = 0.5 * (inside + outside);
      (g(mid) > best_g - 1.0 ? inside : outside) = mid;
    }
    return std::max(std::fabs(outside - best_t), 1e-15);
  };
  const double wl = width(lo), wr = width(hi);

  // 3. Breakpoints at 1, 4, 16, 64 and 256 half-widths either side of the peak.
  double pts[16];
  int n = 0;
  pts[n++] = lo;
  for (const double k : {256.0, 64.0, 16.0, 4.0, 1.0}) {
    const double t = best_t - k * wl;
    if (t > lo) pts[n++] = t;
  }
  for (const double k : {1.0, 4.0, 16.0, 64.0, 256.0}) {
    const double t = best_t + k * wr;
    if (t < hi) pts[n++] = t;
  }
  pts[n++] = hi;
  std::sort(pts, pts + n);

  // 4. Globally adaptive Gauss-Kronrod on exp(g - g_peak): the integrand is O(1) at the peak,
  // so the relative tolerance is on Pc itself. g is a sum of terms as large as |g_peak|, so each
  // value of the integrand carries a relative error of about eps |g_peak|: far in the tails
  // (Pc ~ 1e-1000) the achievable accuracy is ~1e-13 |ln Pc|, and refining further is waste.
  const auto f = [&](double t) { return std::exp(g(t) - best_g); };
  const double noise = std::numeric_limits<double>::epsilon() * (1.0 + std::fabs(best_g));
  const QuadratureResult q = integrate_adaptive(f, std::span<const double>(pts, n),
                                                std::max(1e-13, 100 * noise), 0.0, 400, noise);
  const double total = q.value, err_total = q.abs_error;
  const double log_pc = best_g + std::log(total);
  double pc = std::exp(log_pc);
  if (pc > 1) pc = 1;  // rounding at Pc ~ 1
  PcResult out = finish(res, std::min(log_pc, 0.0), 0);
  out.pc = pc;
  // Quadrature error plus the rounding of the log-scaled form (~ulp * |log pc|).
  out.abs_error = std::exp(best_g) * err_total + pc * 4e-16 * (1 + std::fabs(log_pc));
  return out;
}

PcResult pc_foster(const EncounterPlane& plane, double hbr) {
  const PrincipalPlane p = principal_plane(plane, hbr);
  if (!p.usable) {
    PcResult r;
    r.method = "foster";
    r.pc = std::numeric_limits<double>::quiet_NaN();
    r.log10_pc = r.pc;
    r.warnings.push_back("the encounter-plane covariance has no positive eigenvalue: no Pc");
    return r;
  }
  PcResult r = pc_foster_principal(p.xm, p.ym, p.sigma_x, p.sigma_y, hbr);
  if (p.repaired) {
    r.covariance_repaired = true;
    r.warnings.push_back(kClippedWarning);
  }
  return r;
}

}  // namespace apsis::compute

// ---- the method interface -----------------------------------------------------------------

#include "compute/pc/pc_methods.h"

namespace apsis::compute {
namespace {
class FosterMethod : public PcMethod {
 public:
  std::string name() const override { return "foster"; }
  std::string description() const override {
    return "2-D Pc, Foster's integral by adaptive quadrature in principal axes (reference, "
           "1e-10 relative)";
  }
  PcResult compute(const PcInput& in, const PcOptions&) const override {
    return pc_foster(in.plane, in.hbr);
  }
};
}  // namespace

std::unique_ptr<PcMethod> make_foster_method() { return std::make_unique<FosterMethod>(); }

}  // namespace apsis::compute
