#include "report/plot/ticks.h"

#include <cmath>
#include <cstdio>

namespace apsis::report {

namespace {
// x rounded to 1, 2 or 5 times a power of ten.
double nice(double x) {
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  const double nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double step = nice((hi - lo) / std::max(1, target - 1));
  const double start = std::ceil(lo / step - 1e-9) * step;
  for (double t = start; t <= hi + 1e-9 * step; t += step) {
    out.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
    if (out.size() > 100) break;
  }
  return out;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> out;
  if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) return out;
  const int k0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int k1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  int decades_inside = 0;
  for (int k = k0; k <= k1; ++k) {
    const double t = std::pow(10.0, k);
    if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ++decades_inside;
  }
  const bool with_2_5 = decades_inside < 3;
  for (int k = k0; k <= k1 && out.size() < 100; ++k) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !with_2_5) continue;
      const double t = m * std::pow(10.0, k);
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) out.push_back(t);
    }
  }
  return out;
}

std::vector<std::string> log_tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  // One notation an axis: plain numbers when every tick lies in [0.001, 1000], else powers of
  // ten for all (an axis read "0.001, 10^-4, 10^-5" and "10^5, 10^4, 1000, 100").
  bool plain = true;
  for (double t : ticks) {
    const long k = std::lround(std::floor(std::log10(t) + 1e-9));
    plain = plain && k >= -3 && k <= 3;
  }
  for (double t : ticks) {
    const double e = std::log10(t);
    const long k = std::lround(std::floor(e + 1e-9));
    const double m = t / std::pow(10.0, static_cast<double>(k));
    if (plain) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.*f", k < 0 ? static_cast<int>(-k) : 0, t);
      out.push_back(buf);
    } else {
      std::string sup;
      for (char c : std::to_string(k)) sup += compute::superscript(c);
      char buf[16] = "";
      if (std::fabs(m - 1) > 1e-6) std::snprintf(buf, sizeof buf, "%.0f\xC3\x97", m);
      out.push_back(std::string(buf) + "10" + sup);
    }
  }
  return out;
}

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  if (ticks.empty()) return out;
  const double step = ticks.size() > 1 ? std::fabs(ticks[1] - ticks[0]) : std::fabs(ticks[0]);
  int decimals = step > 0 ? std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9))) : 0;
  decimals = std::min(decimals, 10);
  for (double t : ticks) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, t);
    out.push_back(compute::with_minus_signs(buf));
  }
  return out;
}

}  // namespace apsis::report
