#include "compute/pc/chan1997.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  const double log_pc = peak + std::log(sum);
  set_log_pc(r, log_pc);
  // The terms dropped (k >= m) are Poisson(k; v/2) P(k+1, u/2) <= Poisson(k; v/2) P(m+1, u/2):
  // together at most P(m, v/2) P(m+1, u/2) (P(m, v/2) = Pr(Poisson(v/2) >= m)). Far from the
  // disk (v/2 >> m) that bound is the whole Pc: the fixed term rule then gives a lower bound
  // only, off by orders of magnitude.
  const double log_tail = log_gamma_p(m, 0.5 * v) + log_gamma_p(m + 1, 0.5 * u);
  r.abs_error = std::exp(log_tail);
  if (log_tail > log_pc + std::log(1e-3)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "Orekit's %d-term rule truncates the series here (u = %.3g, v = %.3g); "
                  "the terms dropped can add up to 10^%.4g, %.3g times the sum: a lower bound, "
                  "not reliable",
                  m, u, v, log_tail / std::log(10.0), std::exp(std::min(log_tail - log_pc, 700.0)));
    r.warnings.push_back(buf);
  }
  return r;
}

PcResult pc_chan1997(const EncounterPlane& plane, double hbr) {
  return pc_in_principal_axes(plane, hbr, "chan1997", pc_chan1997_principal);
}

std::unique_ptr<PcMethod> make_chan1997_method() {
  return std::make_unique<FunctionPcMethod>(
      "chan1997",
      "2-D Pc, Chan's (1997) equal-area series with Orekit's 3/10/20/60-term rule "
      "(approximate)",
      pc_chan1997);
}

}  // namespace apsis::compute
