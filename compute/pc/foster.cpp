#include "compute/pc/foster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/constants.h"
#include "compute/numerics/log_peak.h"
#include "compute/numerics/quadrature.h"
#include "compute/pc/principal_plane.h"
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
    f[k] = nodes[k].second * std::exp(-x * x) * erf_difference((Z + h) * inv_dz, (Z - h) * inv_dz);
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

// The hard geometry (the disk large against one sigma, or the mean many sigmas away) by fixed
// Gauss-Kronrod rules along the axis A whose Gaussian is the narrow or the steep factor, the
// chord across the other axis B in closed form (an erf difference). Along A, a = R sin(phi)
// (removing the chord's square-root ends); the Gaussian is scaled by its value at a*, the
// point of [-R, R] nearest the mean, in closed form, so nothing underflows however far the mean
// is: Pc = exp(-e0) * sum. The rule covers only the a where the Gaussian is within kDrop nats of
// its value at a*; the chord factor, ignored in that choice, may vary by at most kChordNats
// across the disk (R (|mB| + R) / sB^2, the bound of its log slope times R), which also keeps it
// smooth on the scale of R (no erf step: sB >= 0.3 R). So the part left out is below
// exp(kChordNats - kDrop) = 4e-18 of Pc. The interval is split into pieces (then twice as many),
// each a 31-point Kronrod rule with its embedded 15-point Gauss rule; the case is accepted when the
// summed |K31 - G15| is at most 1e-7 of the value: for an analytic integrand the Kronrod
// error is about the Gauss one to the power 1.5 (~3e-11 at worst; measured against the
// 40-digit oracle: worst 1e-14). false sends the case to the adaptive path.
// erf(m + h) - erf(m - h), h >= 0 [-]: the chord's erf difference, with no digits lost when the
// chord is narrow against sigma (h (|m| + 1) < 0.01, where erf_difference would cancel to a
// relative 1e-16 / h): (4 / sqrt(pi)) e^(-m^2) int_0^h e^(-s^2) cosh(2 m s) ds by its Taylor
// series to h^5, the first term left out ~(h (|m| + 1))^6 / 7 < 2e-13 relative.
double chord_erf_difference(double m, double h) {
  const double am = std::fabs(m);
  if (h * (am + 1) < 0.01) {
    const double m2 = m * m, h2 = h * h;
    const double series =
        h * (1 + h2 * ((2 * m2 - 1) / 3 + h2 * ((2 * m2 * m2 / 3 - 2 * m2 + 0.5) / 5)));
    return 2.25675833419102514553 * std::exp(-m2) * series;  // 4 / sqrt(pi)
  }
  return erf_difference(am + h, am - h);
}

constexpr double kDrop = 50.0;       // nats kept below the Gaussian's peak on the disk
constexpr double kChordNats = 10.0;  // largest log variation of the chord factor allowed

struct AxisRule {
  double mA, sA, mB, sB;  // mean and sigma along the integration axis A and the chord axis B [m]
};

bool foster_hard_axis(const AxisRule& ax, double r, PcResult& out) {
  using Kronrod = boost::math::quadrature::gauss_kronrod<double, 31>;
  using Gauss = boost::math::quadrature::gauss<double, 15>;
  const double mA = ax.mA, sA = ax.sA, mB = std::fabs(ax.mB), sB = ax.sB;
  if (!(r * (mB + r) <= kChordNats * sB * sB)) return false;
  // The chord's erfc (argument (mB - R) / (sqrt 2 sB) < 24.8) stays above 1e-270.
  if (!((mB - r) < 35 * sB)) return false;
  const double a_star = std::clamp(mA, -r, r);
  const double q = mA - a_star;  // beyond the disk's end along A [m], 0 inside
  const double e0 = 0.5 * (q / sA) * (q / sA);
  const double D = std::sqrt(q * q + 2 * kDrop * sA * sA);
  // Extents of the kept interval below and above a*, without cancelling for a far mean.
  const double toward = 2 * kDrop * sA * sA / (D + std::fabs(q));  // away from the mean side
  const double below = q > 0 ? toward : D + std::fabs(q);
  const double above = q < 0 ? toward : D + std::fabs(q);
  // phi of a = a* - below and a* + above, through R - a and R + a kept exact.
  auto phi_of = [r](double a, double r_minus_a, double r_plus_a) {
    return std::atan2(a, std::sqrt(std::max(0.0, r_minus_a) * std::max(0.0, r_plus_a)));
  };
  const double lo_a = std::max(-r, a_star - below), hi_a = std::min(r, a_star + above);
  const double phi_lo =
      lo_a <= -r ? -0.5 * kPi : phi_of(lo_a, (r - a_star) + below, (r + a_star) - below);
  const double phi_hi =
      hi_a >= r ? 0.5 * kPi : phi_of(hi_a, (r - a_star) - above, (r + a_star) + above);
  if (!(phi_hi > phi_lo)) return false;
  const double inv_2sa2 = 0.5 / (sA * sA), inv_db = 0.70710678118654752440 / sB;
  const double shift = a_star - mA;  // -q
  // Integrand in phi: c * exp(-((a - mA)^2 - (a* - mA)^2) / (2 sA^2)) * erf difference.
  auto f = [&](double phi) {
    const double s = std::sin(phi), co = std::cos(phi);
    const double a = r * s, c = r * co;
    // a - a*, exact near the end a* = +-R: R - a = c^2 / (R + a).
    const double delta = a_star == r    ? -c * c / (r + a)
                         : a_star == -r ? c * c / (r - a)
                                        : a - a_star;
    const double expo = -delta * (delta + 2 * shift) * inv_2sa2;
    return c * std::exp(expo) * chord_erf_difference(mB * inv_db, c * inv_db);
  };
  const auto& xk = Kronrod::abscissa();
  const auto& wk = Kronrod::weights();
  const auto& wg = Gauss::weights();
  // Pieces of about 10 widths (sigmas) of the Gaussian in phi each (da = c dphi, and near an end of
  // the disk the width is sqrt(sA / R)): 2 for a disk far larger than sigma, more when the kept
  // interval spans the disk.
  const double c_star = std::sqrt(std::max(0.0, (r - a_star) * (r + a_star)));
  const double width_phi = sA / std::sqrt(c_star * c_star + sA * r);
  const int first =
      std::clamp(static_cast<int>(std::ceil((phi_hi - phi_lo) / (10 * width_phi))), 2, 6);
  for (const int pieces : {first, 2 * first}) {
    double sum_k = 0, sum_diff = 0;
    const double h = 0.5 * (phi_hi - phi_lo) / pieces;
    for (int p = 0; p < pieces; ++p) {
      const double mid = phi_lo + (2 * p + 1) * h;
      const double fc = f(mid);
      // Boost's 31-point table: index 0 the centre, odd indices the 15-point Gauss nodes.
      double k = wk[0] * fc, g = wg[0] * fc;
      for (size_t j = 1; j < xk.size(); ++j) {
        const double sum = f(mid - h * xk[j]) + f(mid + h * xk[j]);
        k += wk[j] * sum;
        if (j % 2 == 0) g += wg[j / 2] * sum;
      }
      sum_k += k * h;
      sum_diff += std::fabs(k - g) * h;
    }
    if (!(sum_k > 1e-290) || !std::isfinite(sum_k)) return false;
    if (!(sum_diff <= 1e-7 * sum_k)) continue;
    // 1 / (sA sqrt(2 pi)) of the Gaussian, 1/2 of the erf difference.
    const double log_pc = std::log(sum_k * 0.5 / (sA * 2.50662827463100050242)) - e0;
    out.pc = std::min(1.0, std::exp(log_pc));
    out.log10_pc = std::min(0.0, log_pc / kLn10);
    const double d = sum_diff / sum_k;
    // The Kronrod error ~ the Gauss one ^ 1.5; floor: the erf differences' rounding (1e-13) and
    // the rounding of e0 (ulp |e0|) far out.
    out.abs_error = out.pc * (std::max(std::pow(d, 1.5), 1e-13) + 4e-16 * e0);
    out.terms = pieces * 31;  // evaluations of the accepted rule
    return true;
  }
  return false;
}

// Along the minor axis (the narrow Gaussian of a disk large against sigma_x, the chord across
// the major axis smooth), else along the major axis (a mean far along it, the chord across the
// minor axis smooth).
bool foster_hard(double xm, double ym, double sx, double sy, double r, PcResult& out) {
  return foster_hard_axis({xm, sx, ym, sy}, r, out) || foster_hard_axis({ym, sy, xm, sx}, r, out);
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
  // The nested rules cannot resolve a chord whose erf is a near step (minor sigma far below R).
  if (sx > 0.1 * hbr && foster_fast(xm, ym, sx, sy, hbr, res)) return res;
  if (foster_hard(xm, ym, sx, sy, hbr, res)) return res;
  // The adaptive path integrates along the MAJOR axis, where the Gaussian is widest, with the
  // chord across the minor axis in closed form. Every feature of that integrand is known in
  // advance, so breakpoints go straight there instead of being searched for:
  // - the Gaussian's peak and its +-1, 3, 8 sigma (theta = asin((X + k sX) / R));
  // - the chord's edges, where the chord half-length c = R cos(theta) passes |Z| + k sZ (when
  //   the minor sigma is small the erf is a near step there);
  // - near the disk's ends and centre, the widths of the far-tail peaks (the mean outside the
  //   disk puts the integrand's maximum on its boundary).
  const double pi = kPi;
  const double X = ym, sX = sy, Z = xm, sZ = sx;
  const LogIntegrand g{X, Z, sX, sZ, hbr};
  const double lo = -0.5 * pi, hi = 0.5 * pi;
  std::vector<double> pts;
  pts.reserve(64);
  pts.push_back(lo);
  pts.push_back(hi);
  for (const double k : {-8.0, -3.0, -1.0, 0.0, 1.0, 3.0, 8.0}) {
    const double u = (X + k * sX) / hbr;
    if (u > -1 && u < 1) pts.push_back(std::asin(u));
  }
  for (const double k : {-6.0, -2.0, 0.0, 2.0, 6.0}) {
    const double c = (std::fabs(Z) + k * sZ) / hbr;
    if (c > 0 && c < 1) {
      pts.push_back(std::acos(c));
      pts.push_back(-std::acos(c));
    }
  }
  if (std::fabs(X) > hbr - 3 * sX) {
    // Mean beyond (or near) the disk's end along X: the peak sits at the end theta = +-pi/2
    // nearest to it, exp(-(|X| - R) R d^2 / (2 sX^2)) in d = pi/2 - |theta|.
    const double w = std::min(0.3, sX / std::sqrt(hbr * std::max(sX, std::fabs(X) - hbr + sX)));
    const double end = X >= 0 ? hi : lo, dir = X >= 0 ? -1.0 : 1.0;
    for (const double k : {1.0, 4.0, 16.0}) pts.push_back(end + dir * k * w);
  }
  if (std::fabs(Z) > hbr - 3 * sZ) {
    // Mean beyond (or near) the disk's side along Z: the chord is longest at theta = 0.
    const double wz = std::min(0.3, sZ / std::sqrt(hbr * std::max(sZ, std::fabs(Z) - hbr + sZ)));
    for (const double k : {1.0, 4.0}) {
      pts.push_back(k * wz);
      pts.push_back(-k * wz);
    }
  }
  // The scale and the breakpoints of the true peak: with the mean outside the disk and off both
  // axes the maximum sits on the edge at an angle none of the points above names, in a peak as
  // narrow as sigma / sqrt(R |b|) [rad], and the log integrand is ~|b|^2 / sigma^2 there: a
  // scale taken at fixed points could be thousands of nats low and exp() overflow.
  const LogPeak peak = locate_log_peak(g, lo, hi, pts);
  const double best_g = peak.log_max;
  if (!std::isfinite(best_g)) {
    res.pc = std::numeric_limits<double>::quiet_NaN();
    res.log10_pc = res.pc;
    res.warnings.push_back("foster: the integrand is nowhere finite (invalid input): no Pc");
    return res;
  }
  add_peak_breakpoints(pts, peak, lo, hi);
  const int n = static_cast<int>(pts.size());

  // Plain arithmetic when nothing can underflow (the mean within 25 sigma of the disk on both
  // axes): the same integrand at a quarter of the cost of its log form.
  const double far_x = std::max(0.0, std::fabs(X) - hbr) / sX;
  const double far_z = std::max(0.0, std::fabs(Z) - hbr) / sZ;
  if (far_x < 25 && far_z < 25) {
    const double inv_sx = 1.0 / sX, inv_dz = 0.70710678118654752440 / sZ;
    const double norm = 0.5 / (sX * 2.50662827463100050242);
    const auto plain = [&](double t) {
      const double c = hbr * std::cos(t), dx = (hbr * std::sin(t) - X) * inv_sx;
      return c * std::exp(-0.5 * dx * dx) * erf_difference((Z + c) * inv_dz, (Z - c) * inv_dz);
    };
    const QuadratureResult q =
        integrate_adaptive(plain, std::span<const double>(pts.data(), n), 1e-13, 0.0, 400);
    const double pc = std::min(1.0, q.value * norm);
    if (pc > 1e-280) {
      res.pc = pc;
      res.log10_pc = std::log10(pc);
      res.abs_error = q.abs_error * norm + pc * 1e-13;  // + the erf differences' rounding
      res.terms = 21 * q.segments;
      return res;
    }
  }

  // 4. Globally adaptive Gauss-Kronrod on exp(g - g_peak): the integrand is O(1) at the peak,
  // so the relative tolerance is on Pc itself. g is a sum of terms as large as |g_peak|, so each
  // value of the integrand carries a relative error of about eps |g_peak|: far in the tails
  // (Pc ~ 1e-1000) the achievable accuracy is ~1e-13 |ln Pc|, and refining further is waste.
  const auto f = [&](double t) { return std::exp(g(t) - best_g); };
  const double noise = std::numeric_limits<double>::epsilon() * (1.0 + std::fabs(best_g));
  const QuadratureResult q = integrate_adaptive(f, std::span<const double>(pts.data(), n),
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
