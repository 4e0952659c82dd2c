#include "compute/pc/alfano2005.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "compute/core/constants.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"
#include "compute/stats/normal.h"

namespace apsis::compute {
namespace {

constexpr int kMinTerms = 10, kMaxTerms = 100000;
constexpr double kLog2 = 0.69314718055994530942;

// log(e^a + e^b), exact for a or b = -inf.
double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

// A weighted sum of exponentials kept as (peak, sum): sum_i w_i e^(l_i) = e^peak * sum. Rescales
// when a larger exponent arrives, so nothing overflows or underflows on the way.
struct LogSum {
  double peak = -std::numeric_limits<double>::infinity(), sum = 0;
  void add(double w, double l) {
    if (l == -std::numeric_limits<double>::infinity()) return;
    if (l > peak) {
      sum = sum * std::exp(peak - l) + w;
      peak = l;
    } else {
      sum += w * std::exp(l - peak);
    }
  }
  double log() const {
    return sum > 0 ? peak + std::log(sum) : -std::numeric_limits<double>::infinity();
  }
};

}  // namespace

int alfano2005_terms(double xm, double ym, double sx, double sy, double hbr) {
  const double smallest = std::min({sx, sy, std::hypot(xm, ym)});
  // A ratio that is an integer up to rounding takes that integer (a few ulps up): an exact 1 m
  // miss comes out of the projection and the rotation as 1 +- 1 ulp, and int() would otherwise
  // drop a term (Orekit's equatorial-vs-polar case needs M = 5 * 10 / 1 = 50).
  const double ratio = 5 * hbr / smallest * (1 + 8 * std::numeric_limits<double>::epsilon());
  // Clamped in double before the conversion: a double outside int's range (a negative HBR of
  // 1e300 given to this public function) makes static_cast<int> undefined behaviour.
  if (!(ratio < kMaxTerms)) return kMaxTerms;  // +inf at zero miss, NaN
  if (!(ratio > kMinTerms)) return kMinTerms;
  return static_cast<int>(ratio);
}

PcResult pc_alfano2005_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcResult r;
  r.method = "alfano2005";
  if (!prepare_principal(xm, ym, sx, sy, hbr, r)) return r;
  const int m = alfano2005_terms(xm, ym, sx, sy, hbr);
  r.terms = m;
  const double two_vx = 2 * sx * sx;

  // log of a strip at x in [-R, 0]: the chord's probability in y, times 2 for Alfano's erf
  // difference (erf(b/sqrt2) - erf(a/sqrt2) = 2 P(a < Z < b)), times the density folded on
  // x -> -x (unnormalised; the factor is applied at the end).
  auto log_strip = [&](double x) {
    const double c = std::sqrt(std::max((hbr - x) * (hbr + x), 0.0));  // half-chord [m]
    const double py = log_normal_interval((-ym - c) / sy, (-ym + c) / sy);
    const double gx = log_add(-(x - xm) * (x - xm) / two_vx, -(x + xm) * (x + xm) / two_vx);
    return kLog2 + py + gx;
  };

  // Alfano's weights: 2 for the moved first node, 4 for odd nodes, 2 for interior even nodes and
  // 1 for x = 0 (the end of the folded interval). log Pc of the rule with `strips` strips.
  auto log_rule = [&](int strips) {
    const double dx = hbr / (2.0 * strips);
    LogSum s;
    s.add(2.0, log_strip(0.015 * dx - hbr));
    for (int i = 1; i <= strips; ++i) s.add(4.0, log_strip((2.0 * i - 1.0) * dx - hbr));
    for (int i = 1; i < strips; ++i) s.add(2.0, log_strip(2.0 * i * dx - hbr));
    s.add(1.0, log_strip(0.0));
    return std::log(dx / (3 * sx * std::sqrt(8 * kPi))) + s.log();
  };
  const double log_pc = log_rule(m);
  set_log_pc(r, log_pc);
  // The error, estimated by the rule with half the strips (Simpson's error falls with the strip
  // width, so the difference overstates the finer rule's): Orekit's term count looks at the
  // sigmas and the miss, not at the width of a peak on the disk's edge, which far outside the
  // disk can be narrower than R / M.
  const double log_half = log_rule(std::max(m / 2, 1));
  const double diff = std::fabs(std::expm1(std::min(log_half - log_pc, 700.0)));
  r.abs_error = r.pc * diff;
  if (diff > 1e-2) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "the %d-strip Simpson rule and the rule with half its strips differ "
                  "by a factor %.3g: the strips do not resolve the integrand (a feature narrower "
                  "than R / M), not reliable",
                  m, std::exp(std::min(std::fabs(log_half - log_pc), 700.0)));
    r.warnings.push_back(buf);
  }
  return r;
}

PcResult pc_alfano2005(const EncounterPlane& plane, double hbr) {
  return pc_in_principal_axes(plane, hbr, "alfano2005", pc_alfano2005_principal);
}

std::unique_ptr<PcMethod> make_alfano2005_method() {
  return std::make_unique<FunctionPcMethod>(
      "alfano2005",
      "2-D Pc, Alfano's (2005) Simpson series with Orekit's term count "
      "M = clamp(5R/min(sx, sy, miss), 10, 1e5) (carries the series' error)",
      pc_alfano2005);
}

}  // namespace apsis::compute
