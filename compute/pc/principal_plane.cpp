#include "compute/pc/principal_plane.h"

#include <Eigen/Eigenvalues>
#include <boost/math/special_functions/gamma.hpp>
#include <cstdio>
#include <utility>

#include "compute/conjunction/covariance_repair.h"

namespace apsis::compute {

PrincipalPlane principal_plane(const EncounterPlane& plane, double hbr) {
  PrincipalPlane p;
  const RepairedCovariance2d rep = repair_covariance_2d(plane.cov, hbr);
  if (!rep.usable) {
    p.usable = false;
    return p;
  }
  p.repaired = rep.repaired;
  // The repair's own decomposition: decomposing the clipped matrix again would lose a clipped
  // eigenvalue far below the other to rounding.
  const Vector2d ev = rep.eigenvalues_used;  // ascending: column 0 is the minor axis
  p.xm = rep.eigenvectors.col(0).dot(plane.miss);
  p.ym = rep.eigenvectors.col(1).dot(plane.miss);
  p.sigma_x = std::sqrt(ev(0));
  p.sigma_y = std::sqrt(ev(1));
  return p;
}

bool prepare_principal(double& xm, double& ym, double& sigma_x, double& sigma_y, double& hbr,
                       PcResult& out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (std::isnan(hbr) || !std::isfinite(xm) || !std::isfinite(ym) || !std::isfinite(sigma_x) ||
      !std::isfinite(sigma_y) || !(sigma_x > 0) || !(sigma_y > 0)) {
    out.pc = nan;
    out.log10_pc = nan;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "invalid principal-axis input (xm %g, ym %g, sigma_x %g, sigma_y %g, HBR %g m): "
                  "no Pc",
                  xm, ym, sigma_x, sigma_y, hbr);
    out.warnings.push_back(buf);
    return false;
  }
  if (!(hbr > 0)) {  // HBR = 0 (or negative, which CARA sets to 0): no area, no collision
    out.pc = 0;
    out.log10_pc = -std::numeric_limits<double>::infinity();
    return false;
  }
  if (std::isinf(hbr)) {
    out.pc = 1;
    out.log10_pc = 0;
    return false;
  }
  if (sigma_x > sigma_y) {  // the series are written for x along the minor axis
    std::swap(sigma_x, sigma_y);
    std::swap(xm, ym);
  }
  return true;
}

double log_gamma_p(double a, double x) {
  if (!(x > 0)) return -std::numeric_limits<double>::infinity();
  // Boost's gamma_p is accurate but underflows for a tiny x (P ~ x^a / a!, e.g. u ~ 1e-8 and
  // a = 60). Below x < a + 1 the series P = x^a e^-x / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n)),
  // whose positive terms fall by x / (a + n) < 1, is summed in log form instead.
  if (x >= a + 1.0) return std::log(boost::math::gamma_p(a, x));
  double term = 1.0, sum = 1.0;
  for (int n = 1; n < 1000000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return a * std::log(x) - x - std::lgamma(a + 1.0) + std::log(sum);
}

void set_log_pc(PcResult& r, double log_pc) {
  constexpr double kLn10 = 2.30258509299404568402;
  if (std::isnan(log_pc)) {
    r.pc = log_pc;
    r.log10_pc = log_pc;
    return;
  }
  log_pc = std::min(log_pc, 0.0);  // rounding at Pc ~ 1
  r.log10_pc = log_pc / kLn10;
  r.pc = std::exp(log_pc);
  if (r.pc == 0 && std::isfinite(log_pc)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "Pc = 10^%.6g is below the double range: reported as 0 (log10_pc keeps it)",
                  r.log10_pc);
    r.warnings.push_back(buf);
  }
}

}  // namespace apsis::compute
