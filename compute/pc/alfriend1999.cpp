#include "compute/pc/alfriend1999.h"

#include <cmath>

#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {
namespace {

// Both formulas are evaluated in log form so that a far-tail miss (dm ~ 40 and beyond) keeps
// log10_pc when the value underflows.
void finish(PcResult& r, double log_pc, const char* what) {
  r.terms = 1;
  if (log_pc > 0) {
    r.warnings.push_back(std::string(what) +
                         " exceeds 1 (HBR not small against the sigmas, or "
                         "a near-zero miss): capped at 1");
  }
  set_log_pc(r, log_pc);
}

}  // namespace

PcResult pc_alfriend1999_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcResult r;
  r.method = "alfriend1999";
  if (!prepare_principal(xm, ym, sx, sy, hbr, r)) return r;
  const double dm2 = (xm / sx) * (xm / sx) + (ym / sy) * (ym / sy);
  const double log_pc = 2 * std::log(hbr) - std::log(2 * sx * sy) - 0.5 * dm2;
  finish(r, log_pc, "the constant-density approximation R^2/(2 sx sy) exp(-dm^2/2)");
  return r;
}

PcResult pc_alfriend1999max_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcResult r;
  r.method = "alfriend1999max";
  if (!prepare_principal(xm, ym, sx, sy, hbr, r)) return r;
  const double dm2 = (xm / sx) * (xm / sx) + (ym / sy) * (ym / sy);
  // dm = 0: log(0) = -inf gives +inf, the formula's divergence, which finish() caps at 1.
  const double log_pc = 2 * std::log(hbr) - 1.0 - std::log(dm2) - std::log(sx * sy);
  finish(r, log_pc, "the maximum-Pc formula R^2/(e dm^2 sx sy)");
  return r;
}

PcResult pc_alfriend1999(const EncounterPlane& plane, double hbr) {
  return pc_in_principal_axes(plane, hbr, "alfriend1999", pc_alfriend1999_principal);
}

PcResult pc_alfriend1999max(const EncounterPlane& plane, double hbr) {
  return pc_in_principal_axes(plane, hbr, "alfriend1999max", pc_alfriend1999max_principal);
}

std::unique_ptr<PcMethod> make_alfriend1999_method() {
  return std::make_unique<FunctionPcMethod>(
      "alfriend1999",
      "2-D Pc, Alfriend et al. (1999) constant density over the disk, "
      "R^2/(2 sx sy) exp(-dm^2/2) (Orekit Alfriend1999; approximate)",
      pc_alfriend1999);
}
std::unique_ptr<PcMethod> make_alfriend1999max_method() {
  return std::make_unique<FunctionPcMethod>(
      "alfriend1999max",
      "2-D maximum Pc over covariance scaling, Alfriend et al. (1999), "
      "R^2/(e dm^2 sx sy) (Orekit Alfriend1999Max; an upper estimate)",
      pc_alfriend1999max);
}

}  // namespace apsis::compute
