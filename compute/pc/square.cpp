#include "compute/pc/square.h"

#include <cmath>
#include <limits>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/constants.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"
#include "compute/stats/normal.h"

namespace apsis::compute {

namespace {
constexpr double kLn10 = 2.30258509299404568402;

// log of P(|X - m| < h) x P(|Y - n| < h) for X ~ N(0, sx^2), Y ~ N(0, sy^2) (log form keeps
// the far tails).
double log_square(const PrincipalPlane& p, double h) {
  return log_normal_interval((p.xm - h) / p.sigma_x, (p.xm + h) / p.sigma_x) +
         log_normal_interval((p.ym - h) / p.sigma_y, (p.ym + h) / p.sigma_y);
}
}  // namespace

PcResult pc_square(const EncounterPlane& plane, double hbr) {
  PcResult r;
  r.method = "square";
  if (!(hbr > 0)) {
    r.pc = 0;
    r.upper_bound = 0;
    r.log10_pc = -std::numeric_limits<double>::infinity();
    return r;
  }
  const PrincipalPlane p = principal_plane(plane, hbr);
  if (!p.usable) {
    r.pc = r.log10_pc = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back("the encounter-plane covariance has no positive eigenvalue: no Pc");
    return r;
  }
  const double equal_area = log_square(p, 0.5 * std::sqrt(kPi) * hbr);
  r.log10_pc = equal_area / kLn10;
  r.pc = std::exp(equal_area);
  r.upper_bound = std::exp(log_square(p, hbr));
  if (p.repaired) {
    r.covariance_repaired = true;
    r.warnings.push_back(kClippedWarning);
  }
  return r;
}

std::unique_ptr<PcMethod> make_square_method() {
  return std::make_unique<FunctionPcMethod>(
      "square",
      "2-D Pc over the equal-area square (CARA mode 0), with the circumscribing square as "
      "upper bound (mode -1)",
      pc_square);
}

}  // namespace apsis::compute
