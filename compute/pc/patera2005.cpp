#include "compute/pc/patera2005.h"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "compute/core/constants.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {
namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

enum class Branch { kOutside, kInside, kTouching };

// Up to three integrals accumulated on the same nodes: the one that drives convergence, a
// companion (the exact special-branch integrand) and the integral of |f| (for the rounding).
struct Values {
  double main = 0, companion = 0, magnitude = 0;
  Values& operator+=(const Values& o) {
    main += o.main;
    companion += o.companion;
    magnitude += o.magnitude;
    return *this;
  }
};

struct Contour {
  double xm, ym, k, r, two_var;  // miss [m], stretch [-], HBR [m], 2 sigma^2 [m^2]
  double r_min2;                 // ~ the least r^2 on the contour [m^2] (scaling)
  Branch branch;

  Values operator()(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double xp = k * (xm + r * c), yp = ym + r * s;
    const double r2 = xp * xp + yp * yp;
    // k R (xm cos + ym sin + R): r^2 dphi/dtheta of the stretched contour.
    const double sweep = k * r * (xm * c + ym * s + r);
    Values v;
    if (branch != Branch::kTouching) {
      v.main = std::exp(-(r2 - r_min2) / two_var) * sweep / r2;
      v.magnitude = std::fabs(v.main);
      return v;
    }
    const double q = r2 / two_var;
    // Orekit's truncated series for (1 - e^-q)/q, coefficients as Orekit has them.
    const double series = 1 - q * (0.5 - q * (1. / 6 - q * (1. / 24 - q / 720)));
    const double exact = q > 0 ? -std::expm1(-q) / q : 1.0;
    v.main = sweep / two_var * series;
    v.companion = sweep / two_var * exact;
    v.magnitude = std::fabs(v.companion);
    return v;
  }
};

// The distance from the origin to the stretched contour (k (xm + R cos t), ym + R sin t) [m]:
// the scale of the normal branches' integrand and of its narrowest feature. A rigorous lower
// bound first (stretching by k >= 1 does not shorten distances, so r >= |miss - R|; and
// r >= |stretched centre| - k R), then the minimum of r^2 over a 128-node grid refined by Brent
// (Boost.Math) around the two best nodes (r^2(t) has at most two local minima), never below the
// bound.
double contour_min_distance(double xm, double ym, double k, double r, double miss) {
  const double bound = std::max({std::fabs(miss - r), std::hypot(k * xm, ym) - k * r, 0.0});
  auto r2 = [&](double t) {
    const double x = k * (xm + r * std::cos(t)), y = ym + r * std::sin(t);
    return x * x + y * y;
  };
  constexpr int kGrid = 128;
  const double h = kTwoPi / kGrid;
  int best[2] = {0, 0};
  double val[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double prev2 = r2(-2 * h), prev = r2(-h);
  for (int i = 0; i <= kGrid; ++i) {
    const double cur = r2(i * h);
    if (prev <= prev2 && prev <= cur) {  // node i - 1 is a local minimum of the grid
      const int slot = val[0] <= val[1] ? 1 : 0;
      if (prev < val[slot]) {
        val[slot] = prev;
        best[slot] = i - 1;
      }
    }
    prev2 = prev;
    prev = cur;
  }
  double found = std::min(val[0], val[1]);
  for (int j = 0; j < 2; ++j) {
    if (!std::isfinite(val[j])) continue;
    std::uintmax_t iterations = 60;
    const auto m =
        boost::math::tools::brent_find_minima(r2, (best[j] - 1) * h, (best[j] + 1) * h,
                                              std::numeric_limits<double>::digits / 2, iterations);
    found = std::min(found, m.second);
  }
  return std::max(bound, std::sqrt(found));
}

}  // namespace

PcResult pc_patera2005_principal(double xm, double ym, double sx, double sy, double hbr,
                                 const Patera2005Options& opt) {
  PcResult res;
  res.method = "patera2005";
  if (!prepare_principal(xm, ym, sx, sy, hbr, res)) return res;

  const double k = sy / sx, sigma = sy;
  const double miss = std::hypot(xm, ym);
  Contour f{xm, ym, k, hbr, 2 * sigma * sigma, 0, Branch::kTouching};
  if (miss > hbr + kPateraEqualityBand) f.branch = Branch::kOutside;
  if (miss < hbr - kPateraEqualityBand) f.branch = Branch::kInside;

  double width;  // a-priori narrowest feature in theta [rad]
  if (f.branch != Branch::kTouching) {
    const double r_min = contour_min_distance(xm, ym, k, hbr, miss);
    f.r_min2 = r_min * r_min;
    width = std::min(r_min, sigma * sigma / r_min) / (k * hbr);
  } else {
    width = sigma / (k * hbr);
  }
  const double log_scale = -f.r_min2 / f.two_var;  // the integral is exp(log_scale) * I
  const double scale = std::exp(log_scale);
  int needed_stage = 0;
  if (opt.resolve_features && width > 0) {
    // Clamped in double before the conversion: a width below ~1e-307 rad makes 4 pi / width
    // overflow to +inf (and a width of +inf gives -inf), where static_cast<int> is undefined.
    const double stages = std::ceil(std::log2(4 * kTwoPi / width));
    needed_stage = !(stages > 0) ? 0 : stages >= 62 ? 62 : static_cast<int>(stages);
  }
  const int min_stages = std::max(opt.min_stages, 1);

  // Hipparchus' stages: stage 0 evaluates both ends, stage n adds 2^(n-1) midpoints.
  Values total = f(0.0);
  total += f(kTwoPi);
  long evaluations = 2;
  Values t{0.5 * kTwoPi * total.main, 0.5 * kTwoPi * total.companion,
           0.5 * kTwoPi * total.magnitude};
  Values old = t;
  bool converged = false, resolved = needed_stage == 0;
  int last_stage = 0;
  for (int n = 1; n < 63; ++n) {
    const long added = 1L << (n - 1);
    if (evaluations + added > opt.max_evaluations) break;
    const double spacing = kTwoPi / static_cast<double>(added);
    Values sum;
    for (long j = 0; j < added; ++j) sum += f((static_cast<double>(j) + 0.5) * spacing);
    evaluations += added;
    old = t;
    t.main = 0.5 * (t.main + sum.main * spacing);
    t.companion = 0.5 * (t.companion + sum.companion * spacing);
    t.magnitude = 0.5 * (t.magnitude + sum.magnitude * spacing);
    last_stage = n;
    if (n < min_stages) continue;
    // Orekit's test, on the unscaled integral (abs_accuracy applies to it).
    const double delta = std::fabs(t.main - old.main);
    converged = delta <= opt.rel_accuracy * 0.5 * (std::fabs(old.main) + std::fabs(t.main)) ||
                delta * scale <= opt.abs_accuracy;
    resolved = n >= needed_stage;
    if (converged && resolved) break;
  }
  res.terms = static_cast<int>(evaluations);

  // Pc and its error from the integral(s).
  double log_pc;
  double err = scale * std::fabs(t.main - old.main) / kTwoPi +
               10 * kEps * scale * t.magnitude / kTwoPi;  // cancellation in the contour sum
  const double integral = t.main / kTwoPi;  // scaled, and without the sign of the branch
  if (f.branch == Branch::kOutside) {
    log_pc =
        integral < 0 ? log_scale + std::log(-integral) : -std::numeric_limits<double>::infinity();
  } else if (f.branch == Branch::kInside) {
    const double value = 1 - scale * integral;
    log_pc = value > 0 ? std::log1p(-scale * integral) : -std::numeric_limits<double>::infinity();
    err += kEps;
  } else {
    const double orekit = integral, exact = t.companion / kTwoPi;
    const double difference = std::fabs(orekit - exact);
    err += difference + std::fabs(t.companion - old.companion) / kTwoPi;
    const bool usable = std::isfinite(orekit) && orekit >= 0 && orekit <= 1;
    char buf[320];
    if (!usable) {
      std::snprintf(buf, sizeof buf,
                    "patera2005 special branch (|miss - R| = %.3g m <= 0.1 m): Orekit's truncated "
                    "series gives %.6g, outside [0, 1] (sigma too small for it); the exact "
                    "integrand's %.10g is returned",
                    std::fabs(miss - hbr), orekit, exact);
      res.warnings.push_back(buf);
    } else if (difference > 1e-6 * exact) {
      std::snprintf(buf, sizeof buf,
                    "patera2005 special branch (|miss - R| = %.3g m <= 0.1 m): Orekit's truncated "
                    "series for (1 - e^-q)/q gives %.10g, the exact integrand %.10g (%+.3g %%); "
                    "Orekit's value is returned, the difference is in abs_error",
                    std::fabs(miss - hbr), orekit, exact, 100 * (orekit / exact - 1));
      res.warnings.push_back(buf);
    }
    const double value = usable ? orekit : exact;
    log_pc = value > 0 ? std::log(value) : -std::numeric_limits<double>::infinity();
  }
  if (log_pc == -std::numeric_limits<double>::infinity()) {
    res.pc = 0;
    res.log10_pc = log_pc;
    res.warnings.push_back(
        converged && resolved
            ? "patera2005: the contour integral is at its rounding level (Pc below abs_error); "
              "reported as 0"
            : "patera2005: the unconverged contour integral gives Pc <= 0; reported as 0");
  } else {
    set_log_pc(res, log_pc);
  }
  res.abs_error = err;
  if (!converged || !resolved) {
    // Nodes more than twice the feature's width apart may all miss it: the stage difference
    // then says nothing, and abs_error becomes the largest possible error.
    const double spacing = kTwoPi / std::ldexp(1.0, last_stage);
    const bool blind = !resolved && spacing > 2 * width;
    if (blind) res.abs_error = std::max(res.abs_error, std::max(res.pc, 1 - res.pc));
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "patera2005: the trapezoid rule stopped at %ld evaluations (budget %d) %s; "
                  "the last two stages differ by %.3g in Pc%s",
                  evaluations, opt.max_evaluations,
                  !resolved ? "before its spacing resolved the integrand's narrowest feature"
                            : "before convergence",
                  scale * std::fabs(t.main - old.main) / kTwoPi,
                  blind ? "; the nodes are more than twice that feature's width apart, so the "
                          "value carries no accuracy (abs_error is the largest possible error)"
                        : "");
    res.warnings.push_back(buf);
  }
  return res;
}

PcResult pc_patera2005(const EncounterPlane& plane, double hbr, const Patera2005Options& options) {
  return pc_in_principal_axes(plane, hbr, "patera2005",
                              [&](double xm, double ym, double sx, double sy, double h) {
                                return pc_patera2005_principal(xm, ym, sx, sy, h, options);
                              });
}

std::unique_ptr<PcMethod> make_patera2005_method() {
  return std::make_unique<FunctionPcMethod>(
      "patera2005",
      "2-D Pc, Patera's (2005) contour integral by Orekit's trapezoid rule (5 to 15 "
      "stages, 1e-6 relative), three branches",
      [](const EncounterPlane& plane, double hbr) { return pc_patera2005(plane, hbr); });
}

}  // namespace apsis::compute
