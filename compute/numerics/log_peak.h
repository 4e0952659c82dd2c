// compute/numerics/log_peak.h: the maximum of a smooth log integrand on an interval, and
// breakpoints that let a quadrature resolve the spike it may be (the log-scaled 2-D Pc paths).
#pragma once
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace apsis::compute {

struct LogPeak {
  double log_max = -std::numeric_limits<double>::infinity();  // max of log f [-]
  double at = 0;                                              // its argument
  std::vector<double> breakpoints;  // each peak within `keep` of the top and its half widths
};

// Maximum of log_f on [lo, hi]. log_f must be smooth on the scale of the interval even where f
// is a spike (in the 2-D Pc integrals it is a trigonometric quadratic form plus log terms, with
// ~|b|^2 / sigma^2 nats of dynamic range): a grid of `cells` cells plus the caller's feature
// points brackets each local maximum of log f, and Brent's method refines each bracket. Every
// local maximum within `keep` nats of the top gets breakpoints at itself and at 1/4 .. 8 times
// its half widths on either side, the distances at which log f has fallen by 2 (two standard
// deviations of a Gaussian peak), found by bisection on the log distance. About 64 + 30 per local
// maximum + 40 per side evaluations. features outside [lo, hi] are clamped.
template <class F>
LogPeak locate_log_peak(F&& log_f, double lo, double hi, const std::vector<double>& features,
                        int cells = 64, double keep = 40) {
  std::vector<double> t(features);
  for (int k = 0; k <= cells; ++k) t.push_back(lo + (hi - lo) * k / cells);
  for (double& u : t) u = std::clamp(u, lo, hi);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  const int m = static_cast<int>(t.size());
  std::vector<double> v(m);
  for (int i = 0; i < m; ++i) v[i] = log_f(t[i]);
  struct Max {
    double t, g;
  };
  std::vector<Max> maxima;
  int last = -2;  // grid index of the last local maximum
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(v[i])) continue;
    if ((i > 0 && v[i] < v[i - 1]) || (i + 1 < m && v[i] < v[i + 1])) continue;
    if (last == i - 1 && v[i] == v[i - 1]) continue;  // a flat top: one bracket is enough
    last = i;
    const double a = t[std::max(i - 1, 0)], b = t[std::min(i + 1, m - 1)];
    Max best{t[i], v[i]};
    if (b > a) {
      std::uintmax_t iterations = 200;
      const auto r = boost::math::tools::brent_find_minima(
          [&](double u) {
            const double g = log_f(u);
            return std::isnan(g) ? std::numeric_limits<double>::infinity() : -g;
          },
          a, b, std::numeric_limits<double>::digits / 2, iterations);
      if (-r.second > best.g) best = {r.first, -r.second};
    }
    maxima.push_back(best);
  }
  LogPeak out;
  for (const Max& p : maxima) {
    if (p.g > out.log_max) out.log_max = p.g, out.at = p.t;
  }
  if (!std::isfinite(out.log_max)) return out;
  for (const Max& p : maxima) {
    if (p.g < out.log_max - keep) continue;
    out.breakpoints.push_back(p.t);
    for (const double dir : {-1.0, 1.0}) {
      const double room = dir > 0 ? hi - p.t : p.t - lo;
      if (!(room > 0)) continue;
      // Half width on this side: log f(t + dir d) = log f(t) - 2, bisected on ln d in
      // [ln 1e-15, ln room]; log f still above that at the end of the room: the room is it.
      double a = std::log(1e-15 * (1 + std::fabs(p.t))), b = std::log(room);
      if (log_f(p.t + dir * room) < p.g - 2) {
        for (int it = 0; it < 60 && b - a > 1e-3; ++it) {
          const double mid = 0.5 * (a + b);
          if (log_f(p.t + dir * std::exp(mid)) < p.g - 2) {
            b = mid;
          } else {
            a = mid;
          }
        }
      }
      const double w = std::exp(b);
      for (const double k : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        if (k * w < room) out.breakpoints.push_back(p.t + dir * k * w);
      }
    }
  }
  return out;
}

// The quadrature's breakpoints: `pts` with the peak's added, clamped to [lo, hi], sorted, with
// points closer than 1e-13 merged (both adaptive 2-D Pc paths use it).
inline void add_peak_breakpoints(std::vector<double>& pts, const LogPeak& peak, double lo,
                                 double hi) {
  pts.insert(pts.end(), peak.breakpoints.begin(), peak.breakpoints.end());
  for (double& t : pts) t = std::clamp(t, lo, hi);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](double a, double b) { return std::fabs(a - b) < 1e-13; }),
            pts.end());
}

}  // namespace apsis::compute
