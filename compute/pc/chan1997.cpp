#include "compute/pc/chan1997.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {

int chan1997_terms(double u, double v) {
  if (u <= 0.01 || v <= 1) return 3;
  if (u <= 1 || v <= 9) return 10;
  if (u <= 25 || v <= 25) return 20;
  return 60;
}

PcResult pc_chan1997_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcResult r;
  r.method = "chan1997";
  if (!prepare_principal(xm, ym, sx, sy, hbr, r)) return r;
  const double u = hbr * hbr / (sx * sy);
  const double v = (xm / sx) * (xm / sx) + (ym / sy) * (ym / sy);
  const int m = chan1997_terms(u, v);
  r.terms = m;

  // log of each term, then a log-sum-exp: e^(-v/2) alone underflows from v ~ 1490 on.
  double logs[60];
  double peak = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < m; ++k) {
    // (v/2)^k with v = 0 is 1 for k = 0 and 0 after (log(0) * 0 would be NaN).
    const double poisson = k == 0 ? -0.5 * v
                                  : (v > 0 ? -0.5 * v + k * std::log(0.5 * v) - std::lgamma(k + 1.0)
                                           : -std::numeric_limits<double>::infinity());
    logs[k] = poisson + log_gamma_p(k + 1, 0.5 * u);
    peak = std::max(peak, logs[k]);
  }
  if (!std::isfinite(peak)) {
    set_log_pc(r, peak);
    return r;
  }
  double sum = 0;
  for (int k = 0; k < m; ++k) sum += std::exp(logs[k] - peak);
  set_log_pc(r, peak + std::log(sum));
  return r;
}

PcResult pc_chan1997(const EncounterPlane& plane, double hbr) {
  return pc_in_principal_axes(plane, hbr, "chan1997", pc_chan1997_principal);
}

namespace {
class Chan1997Method : public PcMethod {
 public:
  std::string name() const override { return "chan1997"; }
  std::string description() const override {
    return "2-D Pc, Chan's (1997) equal-area series with Orekit's 3/10/20/60-term rule "
           "(approximate)";
  }
  PcResult compute(const PcInput& in, const PcOptions&) const override {
    return pc_chan1997(in.plane, in.hbr);
  }
};
}  // namespace

std::unique_ptr<PcMethod> make_chan1997_method() { return std::make_unique<Chan1997Method>(); }

}  // namespace apsis::compute
