#include "compute/stats/random.h"

#include <cmath>

namespace apsis::compute {

ZigguratTables::ZigguratTables() {
  // Doornik (2005), "An improved ziggurat method to generate normal random samples": layer
  // edges of equal area V under f(x) = exp(-x^2/2) (unnormalised), the base layer holding the
  // tail beyond R.
  const auto f = [](double u) { return std::exp(-0.5 * u * u); };
  v = kR * f(kR) + std::sqrt(0.5 * 3.14159265358979323846) * std::erfc(kR * 0.70710678118654752440);
  x[0] = v / f(kR);
  x[1] = kR;
  for (int i = 2; i < kLayers; ++i) x[i] = std::sqrt(-2.0 * std::log(v / x[i - 1] + f(x[i - 1])));
  x[kLayers] = 0.0;
  for (int i = 0; i < kLayers; ++i) {
    ratio[i] = x[i + 1] / x[i];
    scale53[i] = x[i] * 0x1.0p-52;
    scale24[i] = x[i] * 0x1.0p-23;
    limit53[i] = static_cast<int64_t>(ratio[i] * 0x1.0p52);
    limit24[i] = static_cast<int32_t>(ratio[i] * 0x1.0p23);
  }
}

const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables tables;
  return tables;
}

double ziggurat_slow(Xoshiro256pp& g, const ZigguratTables& t, int layer, double u) {
  for (;;) {
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): x = -log(U1)/R, accepted when -2 log(U2) > x^2.
      double xt, yt;
      do {
        xt = -std::log(g.uniform_open()) / ZigguratTables::kR;
        yt = -std::log(g.uniform_open());
      } while (yt + yt < xt * xt);
      return u < 0 ? -(ZigguratTables::kR + xt) : ZigguratTables::kR + xt;
    }
    const double xv = u * t.x[layer];
    // The wedge between the rectangle of this layer and the curve: accept under f.
    const double f0 = std::exp(-0.5 * (t.x[layer] * t.x[layer] - xv * xv));
    const double f1 = std::exp(-0.5 * (t.x[layer + 1] * t.x[layer + 1] - xv * xv));
    if (f1 + g.uniform_open() * (f0 - f1) < 1.0) return xv;
    // Rejected: a fresh draw with full precision.
    const uint64_t bits = g();
    layer = static_cast<int>(bits & 0xFF);
    const int64_t ui = static_cast<int64_t>(bits) >> 11;
    u = static_cast<double>(ui) * 0x1.0p-52;
    if ((ui < 0 ? -ui : ui) < t.limit53[layer]) return static_cast<double>(ui) * t.scale53[layer];
  }
}

}  // namespace apsis::compute
