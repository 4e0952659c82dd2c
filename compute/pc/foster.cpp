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
#include "compute/pc/foster_rules.h"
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

// The common case by nested Gauss-Chebyshev rules (foster_rules.h): 7, then 15, then 31 nodes.
bool foster_fast(double xm_minor, double ym_major, double sx, double sy, double r, PcResult& out) {
  using namespace foster_rules;
  if (!common_rule_applies(xm_minor, ym_major, sx, sy, r)) return false;
  const CommonRule rule(xm_minor, ym_major, sx, sy, r);
  std::array<double, kCommonNodes + 1> f{};  // integrand / y at node k, times y (the weight's y)
  // The nodes of one step at once (vectorised over them).
  auto eval = [&](int first, int step) {
    int ks[kCommonNodes], count = 0;
    double v[kCommonNodes];
    for (int k = first; k <= kCommonNodes; k += step) ks[count++] = k;
    common_rule_values(rule, ks, count, v);
    for (int j = 0; j < count; ++j) f[ks[j]] = v[j];
  };
  // Rule with n = 2^m - 1 nodes uses k multiple of 32 / (n + 1).
  auto rule_sum = [&](int stride) {
    double sum = 0;
    for (int k = stride; k <= kCommonNodes; k += stride) sum += f[k];
    return sum * stride;
  };
  eval(4, 4);
  double coarse = rule_sum(4) * rule.scale;
  eval(2, 4);
  double fine = rule_sum(2) * rule.scale;
  int used = 15;
  if (!common_rules_agree(coarse, fine)) {
    eval(1, 2);
    coarse = fine;
    fine = rule_sum(1) * rule.scale;
    used = 31;
    if (!common_rules_agree(coarse, fine)) return false;
  }
  return common_rule_finish(coarse, fine, used, out);
}

// The hard geometry by fixed Gauss-Kronrod pieces (foster_rules.h), along the minor axis (the
// narrow Gaussian of a disk large against sigma_x, the chord across the major axis smooth), else
// along the major axis (a mean far along it, the chord across the minor axis smooth).
bool foster_hard_axis(double mA, double sA, double mB, double sB, double r, PcResult& out) {
  using namespace foster_rules;
  HardRule rule;
  if (!hard_rule_setup(mA, sA, mB, sB, r, rule)) return false;
  for (const int pieces : {rule.pieces, 2 * rule.pieces}) {
    double sum_k = 0, sum_diff = 0;
    const double h = 0.5 * (rule.phi_hi - rule.phi_lo) / pieces;
    for (int p = 0; p < pieces; ++p) {
      const double mid = rule.phi_lo + (2 * p + 1) * h;
      // The piece's 31 nodes at once (vectorised over them): the centre, then -x_j, +x_j.
      double phi[2 * kKronrodHalf - 1], f[2 * kKronrodHalf - 1];
      phi[0] = mid;
      for (int j = 1; j < kKronrodHalf; ++j) {
        phi[2 * j - 1] = mid - h * kKronrodX[j];
        phi[2 * j] = mid + h * kKronrodX[j];
      }
      hard_rule_values(rule, phi, 2 * kKronrodHalf - 1, f);
      double k = kKronrodW[0] * f[0], g = kGaussW[0] * f[0];
      for (int j = 1; j < kKronrodHalf; ++j) {
        const double sum = f[2 * j - 1] + f[2 * j];
        k += kKronrodW[j] * sum;
        if (j % 2 == 0) g += kGaussW[j / 2] * sum;
      }
      sum_k += k * h;
      sum_diff += std::fabs(k - g) * h;
    }
    const HardOutcome o = hard_rule_finish(rule, sum_k, sum_diff, pieces, out);
    if (o == HardOutcome::accepted) return true;
    if (o == HardOutcome::failed) return false;
  }
  return false;
}

bool foster_hard(double xm, double ym, double sx, double sy, double r, PcResult& out) {
  return foster_hard_axis(xm, sx, ym, sy, r, out) || foster_hard_axis(ym, sy, xm, sx, r, out);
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
// Foster through the one adapter, its batch vectorised across the encounters
// (pc_foster_batch) rather than a loop of compute().
class FosterMethod : public FunctionPcMethod {
 public:
  FosterMethod()
      : FunctionPcMethod("foster",
                         "2-D Pc, Foster's integral by adaptive quadrature in principal axes "
                         "(reference, 1e-10 relative)",
                         pc_foster) {}
  std::vector<PcResult> compute_batch(std::span<const PcInput> in,
                                      const PcOptions&) const override {
    std::vector<EncounterPlane> planes(in.size());
    std::vector<double> hbr(in.size());
    for (size_t i = 0; i < in.size(); ++i) {
      planes[i] = in[i].plane;
      hbr[i] = in[i].hbr;
    }
    std::vector<PcResult> out(in.size());
    pc_foster_batch(planes, hbr, out);
    return out;
  }
};
}  // namespace

std::unique_ptr<PcMethod> make_foster_method() { return std::make_unique<FosterMethod>(); }

}  // namespace apsis::compute
