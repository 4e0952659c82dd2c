// compute/pc/foster_rules.h: the two fixed rules of Foster's 2-D Pc (compute/pc/foster.h), shared
// by its one-at-a-time form (foster.cpp) and its batch forms (foster_batch.cpp, which evaluate the
// same nodes for many encounters at once): their conditions, nodes, integrands and acceptance
// tests, so that both forms give the same values to rounding. Internal to compute/pc.
#pragma once
#include <algorithm>
#include <array>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "compute/core/constants.h"
#include "compute/pc/pc_result.h"
#include "compute/stats/normal.h"

namespace apsis::compute::foster_rules {

constexpr double kLn10 = 2.30258509299404568402;
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kSqrt2Pi = 2.50662827463100050242;

// erf(m + h) - erf(m - h), h >= 0 [-]: the chord's erf difference, with no digits lost when the
// chord is narrow against sigma (h (|m| + 1) < 0.01, where erf_difference would cancel to a
// relative 1e-16 / h): (4 / sqrt(pi)) e^(-m^2) int_0^h e^(-s^2) cosh(2 m s) ds by its Taylor
// series to h^5; the first term left out is ~(h (|m| + 1))^6 / 7 (measured against mpmath at
// 300 digits: worst 7.6e-14 relative, at m = 3).
constexpr double kNarrowChord = 0.01;
inline double chord_series(double m, double h) {
  const double m2 = m * m, h2 = h * h;
  return h * (1 + h2 * ((2 * m2 - 1) / 3 + h2 * ((2 * m2 * m2 / 3 - 2 * m2 + 0.5) / 5)));
}
inline double chord_erf_difference(double m, double h) {
  const double am = std::fabs(m);
  if (h * (am + 1) < kNarrowChord) {
    return 2.25675833419102514553 * std::exp(-m * m) * chord_series(m, h);  // 4 / sqrt(pi)
  }
  return erf_difference(am + h, am - h);
}

// ---- the common rule ------------------------------------------------------------------------
// Nested Gauss-Chebyshev rules of the second kind in plain arithmetic, along the major axis
// (x = xm + R t, the sqrt(1 - t^2) of the chord in the weights; the chord across the minor axis
// by an erf difference): 7, then 15, then 31 nodes, each rule reusing the nodes of the one before
// (cos(k pi / 32)). The integrand left is analytic, so the rules converge geometrically and the
// error of the 2n+1-node rule is about the square of the n-node one's: accepting when two
// successive rules agree to 1e-7 leaves the finer one ~1e-13 off. Trusted only where no feature
// can hide between the nodes: the minor sigma above a tenth of the radius (below it the chord's
// erf is a near step), the major-axis sigma at least a quarter of the radius, the disk within 4
// sigma of the major axis (CARA's test for its GC-64), no underflow. About 15 evaluations.
constexpr int kCommonNodes = 31;  // cos(k pi / 32), k = 1..31

inline bool common_rule_applies(double xm_minor, double ym_major, double sx, double sy, double r) {
  const double X = std::fabs(ym_major), sX = sy;
  if (!(sx > 0.1 * r)) return false;
  if (sX < 0.25 * r) return false;
  const double xlo = X - r, xhi = X + r;
  if (!(xlo > -4 * sX && xhi < std::max(xlo, 0.0) + 4 * sX)) return false;
  // Underflow: the Gaussian factor at the disk's nearest point must stay representable.
  const double nearest = std::max(0.0, X - r) / sX;
  return nearest <= 30 && std::isfinite(xm_minor);
}

// (t, y = sqrt(1 - t^2)) of node k = 1..31.
inline const std::array<std::pair<double, double>, kCommonNodes + 1>& common_nodes() {
  static const auto nodes = [] {
    std::array<std::pair<double, double>, kCommonNodes + 1> t{};
    for (int k = 1; k <= kCommonNodes; ++k) {
      t[k] = {std::cos(k * kPi / (kCommonNodes + 1)), std::sin(k * kPi / (kCommonNodes + 1))};
    }
    return t;
  }();
  return nodes;
}

struct CommonRule {
  double X, Z;            // |miss| along the major and minor axes [m]
  double inv_dx, inv_dz;  // 1 / (sqrt 2 sigma) along them [1/m]
  double r;               // HBR [m]
  double scale;           // R / (sX sqrt(8 pi)) times the weight pi / 32 [-]
  CommonRule(double xm_minor, double ym_major, double sx, double sy, double hbr)
      : X(std::fabs(ym_major)),
        Z(std::fabs(xm_minor)),
        inv_dx(kInvSqrt2 / sy),
        inv_dz(kInvSqrt2 / sx),
        r(hbr),
        scale(hbr / sy / std::sqrt(8.0 * kPi) * kPi / (kCommonNodes + 1)) {}
  // The integrand at node k, times the weight's y.
  double node_value(int k) const {
    const auto& n = common_nodes()[k];
    const double x = (X + r * n.first) * inv_dx;
    const double h = r * n.second;
    return n.second * std::exp(-x * x) * erf_difference((Z + h) * inv_dz, (Z - h) * inv_dz);
  }
};

// The integrand at the nodes ks[0..count) of one encounter, through the array functions of
// compute/numerics/vector_math.h (so that the one-at-a-time form gets their speed too and the
// same values as the batch forms): f[j] = node_value(ks[j]) to a few ulps, the chord's erf
// difference as chord_erf_difference. count <= kCommonNodes (foster_batch.cpp).
void common_rule_values(const CommonRule& rule, const int* ks, int count, double* f);

inline bool common_rules_agree(double coarse, double fine) {
  return std::fabs(fine - coarse) <= 1e-7 * fine;
}

// Fills out from the last two rules; false (the adaptive path) on underflow.
inline bool common_rule_finish(double coarse, double fine, int used, PcResult& out) {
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

// ---- the hard rule --------------------------------------------------------------------------
// The hard geometry (the disk large against one sigma, or the mean many sigmas away) by fixed
// Gauss-Kronrod rules along the axis A whose Gaussian is the narrow or the steep factor, the
// chord across the other axis B in closed form (an erf difference). Along A, a = R sin(phi)
// (removing the chord's square-root ends); the Gaussian is scaled by its value at a*, the point
// of [-R, R] nearest the mean, in closed form, so nothing underflows however far the mean is:
// Pc = exp(-e0) * sum. The rule covers only the a where the Gaussian is within kDrop nats of its
// value at a*; the chord factor, ignored in that choice, may vary by at most kChordNats across
// the disk (R (|mB| + R) / sB^2, the bound of its log slope times R), which also keeps it smooth
// on the scale of R (no erf step: sB >= 0.3 R). So the part left out is below
// exp(kChordNats - kDrop) = 4e-18 of Pc. The interval is split into pieces of about 10 sigmas
// (then twice as many), each a 31-point Kronrod rule with its embedded 15-point Gauss rule; the
// case is accepted when the summed |K31 - G15| is at most 1e-7 of the value: for an analytic
// integrand the Kronrod error is about the Gauss one to the power 1.5 (~3e-11 at worst; measured
// against the 40-digit oracles: worst 2.5e-13, the erf differences' rounding). Otherwise the
// adaptive path.
constexpr double kDrop = 50.0;       // nats kept below the Gaussian's peak on the disk
constexpr double kChordNats = 10.0;  // largest log variation of the chord factor allowed
constexpr double kHardTol = 1e-7;    // largest summed |K31 - G15| / K31 accepted

using Kronrod31 = boost::math::quadrature::gauss_kronrod<double, 31>;
using Gauss15 = boost::math::quadrature::gauss<double, 15>;
constexpr int kKronrodHalf = 16;  // Boost's table: index 0 the centre, even indices Gauss nodes
inline const auto& kKronrodX = Kronrod31::abscissa();
inline const auto& kKronrodW = Kronrod31::weights();
inline const auto& kGaussW = Gauss15::weights();

struct HardRule {
  double r = 0, sA = 0, mB = 0;   // HBR, sigma along A, |miss| along B [m]
  double inv_db = 0;              // 1 / (sqrt 2 sB) [1/m]
  double a_star = 0;              // the point of [-R, R] nearest the mean along A [m]
  double shift = 0;               // a* - mA [m]
  double inv_2sa2 = 0;            // 1 / (2 sA^2) [1/m^2]
  double e0 = 0;                  // (a* - mA)^2 / (2 sA^2): the Gaussian's scale [nats]
  double phi_lo = 0, phi_hi = 0;  // the kept interval in phi [rad]
  int pieces = 2;                 // pieces of the first try

  // a - a*, exact near the end a* = +-R (R - a = c^2 / (R + a)) [m].
  double delta(double a, double c) const {
    return a_star == r ? -c * c / (r + a) : a_star == -r ? c * c / (r - a) : a - a_star;
  }
  // The integrand in phi: c * exp(-((a - mA)^2 - (a* - mA)^2) / (2 sA^2)) * erf difference.
  double value(double phi) const {
    const double a = r * std::sin(phi), c = r * std::cos(phi);
    const double d = delta(a, c);
    const double expo = -d * (d + 2 * shift) * inv_2sa2;
    return c * std::exp(expo) * chord_erf_difference(mB * inv_db, c * inv_db);
  }
};

// value(phi[j]) for j < count (count <= 64), through the array functions (foster_batch.cpp).
void hard_rule_values(const HardRule& rule, const double* phi, int count, double* f);

// false when the rule does not apply along this axis (mA, sA: mean and sigma along the axis of
// integration; mB, sB: across it, the chord's) [m].
inline bool hard_rule_setup(double mA, double sA, double mB_signed, double sB, double r,
                            HardRule& rule) {
  const double mB = std::fabs(mB_signed);
  if (!(r * (mB + r) <= kChordNats * sB * sB)) return false;
  // The chord's erfc (argument (mB - R) / (sqrt 2 sB) < 24.8) stays above 1e-270.
  if (!((mB - r) < 35 * sB)) return false;
  if (!std::isfinite(mA) || !(sA > 0)) return false;
  const double a_star = std::clamp(mA, -r, r);
  const double q = mA - a_star;  // beyond the disk's end along A [m], 0 inside
  const double D = std::sqrt(q * q + 2 * kDrop * sA * sA);
  // Extents of the kept interval below and above a*, without cancelling for a far mean.
  const double toward = 2 * kDrop * sA * sA / (D + std::fabs(q));  // away from the mean side
  const double below = q > 0 ? toward : D + std::fabs(q);
  const double above = q < 0 ? toward : D + std::fabs(q);
  // phi of a = a* - below and a* + above, through R - a and R + a kept exact.
  auto phi_of = [](double a, double r_minus_a, double r_plus_a) {
    return std::atan2(a, std::sqrt(std::max(0.0, r_minus_a) * std::max(0.0, r_plus_a)));
  };
  const double lo_a = std::max(-r, a_star - below), hi_a = std::min(r, a_star + above);
  rule.phi_lo = lo_a <= -r ? -0.5 * kPi : phi_of(lo_a, (r - a_star) + below, (r + a_star) - below);
  rule.phi_hi = hi_a >= r ? 0.5 * kPi : phi_of(hi_a, (r - a_star) - above, (r + a_star) + above);
  if (!(rule.phi_hi > rule.phi_lo)) return false;
  rule.r = r;
  rule.sA = sA;
  rule.mB = mB;
  rule.inv_db = kInvSqrt2 / sB;
  rule.a_star = a_star;
  rule.shift = -q;
  rule.inv_2sa2 = 0.5 / (sA * sA);
  rule.e0 = 0.5 * (q / sA) * (q / sA);
  // Pieces of about 10 widths (sigmas) of the Gaussian in phi each (da = c dphi, and near an end
  // of the disk the width is sqrt(sA / R)): 2 for a disk far larger than sigma, more when the
  // kept interval spans the disk.
  const double c_star = std::sqrt(std::max(0.0, (r - a_star) * (r + a_star)));
  const double width_phi = sA / std::sqrt(c_star * c_star + sA * r);
  rule.pieces =
      std::clamp(static_cast<int>(std::ceil((rule.phi_hi - rule.phi_lo) / (10 * width_phi))), 2, 6);
  return true;
}

enum class HardOutcome { accepted, refine, failed };

// From the summed Kronrod values and |K - G| of `pieces` pieces: fills out when accepted.
inline HardOutcome hard_rule_finish(const HardRule& rule, double sum_k, double sum_diff, int pieces,
                                    PcResult& out) {
  if (!(sum_k > 1e-290) || !std::isfinite(sum_k)) return HardOutcome::failed;
  if (!(sum_diff <= kHardTol * sum_k)) return HardOutcome::refine;
  // 1 / (sA sqrt(2 pi)) of the Gaussian, 1/2 of the erf difference.
  const double log_pc = std::log(sum_k * 0.5 / (rule.sA * kSqrt2Pi)) - rule.e0;
  out.pc = std::min(1.0, std::exp(log_pc));
  out.log10_pc = std::min(0.0, log_pc / kLn10);
  const double d = sum_diff / sum_k;
  // The Kronrod error ~ the Gauss one ^ 1.5; floor: the erf differences' rounding (1e-13) and
  // the rounding of e0 (ulp |e0|) far out.
  out.abs_error = out.pc * (std::max(std::pow(d, 1.5), 1e-13) + 4e-16 * rule.e0);
  out.terms = pieces * 31;  // evaluations of the accepted rule
  return HardOutcome::accepted;
}

}  // namespace apsis::compute::foster_rules
