#include "compute/pc/elrod.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/constants.h"
#include "compute/pc/foster.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"
#include "compute/stats/normal.h"

namespace apsis::compute {

namespace {

struct GcRule {
  std::vector<double> x, y, w;  // nodes, sqrt(1 - x^2), weights with 1/sqrt(8 pi) folded in
};

// The rule for an order, computed once (formula of CARA's GenGCQuad; its tabulated 16- and
// 64-point tables are these values rounded to 16 digits).
const GcRule& gc_rule(int n) {
  static std::mutex mu;
  static std::map<int, GcRule> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  GcRule r;
  const double c = kPi / (n + 1);
  for (int k = n; k >= 1; --k) {
    const double x = std::cos(c * k);
    const double y = std::sqrt(1.0 - x * x);
    r.x.push_back(x);
    r.y.push_back(y);
    r.w.push_back(c * y / std::sqrt(8.0 * kPi));
  }
  return cache.emplace(n, std::move(r)).first->second;
}

}  // namespace

PcResult pc_elrod(const EncounterPlane& plane, double hbr, int order) {
  PcResult r;
  r.method = "elrod";
  if (!(hbr > 0)) {
    r.pc = 0;
    r.log10_pc = -std::numeric_limits<double>::infinity();
    return r;
  }
  if (std::isinf(hbr)) {
    r.pc = 1;
    return r;
  }
  const PrincipalPlane p = principal_plane(plane, hbr);
  if (!p.usable) {
    r.pc = r.log10_pc = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back("the encounter-plane covariance has no positive eigenvalue: no Pc");
    return r;
  }
  // CARA's axes: integrate along the major axis (X), the erf across the minor (Z); both miss
  // components taken non-negative (the Gaussian is symmetric).
  const double xm = std::fabs(p.ym), sx = p.sigma_y;
  const double zm = std::fabs(p.xm), sz = p.sigma_x;
  const double xlo = xm - hbr, xhi = xm + hbr;
  const double nsx = 4.0 * sx;
  const bool gc_ok = xlo > -nsx && xhi < std::max(xlo, 0.0) + nsx;
  if (!gc_ok) {
    r = pc_foster_principal(p.xm, p.ym, p.sigma_x, p.sigma_y, hbr);
    r.method = "elrod";
    r.terms = 0;
    r.warnings.push_back(
        "Gauss-Chebyshev not accurate here (disk not well inside 4 sigma): adaptive integral "
        "used, as CARA's PcCircle does");
  } else {
    const GcRule& rule = gc_rule(order);
    const double dx = std::sqrt(2.0) * sx, dz = std::sqrt(2.0) * sz;
    double sum = 0;
    for (size_t i = 0; i < rule.x.size(); ++i) {
      const double x = (xm + hbr * rule.x[i]) / dx;
      const double h = hbr * rule.y[i];
      sum += rule.w[i] * std::exp(-x * x) * erf_difference((zm + h) / dz, (zm - h) / dz);
    }
    const double gc = hbr / sx * sum;
    // CARA's trust test looks at the major axis only. Across the minor axis the chord's
    // probability is a near step where the minor sigma is far below R, and with the mean outside
    // the disk the integrand can be a spike narrower than the node spacing: the rule is then off
    // by orders of magnitude, either way. CARA does not estimate the rule's error; the accurate
    // integral gives it, and past 1e-3 relative (the rule's worst on CARA's own cases is 2.8e-4,
    // pc-cara-notes 5.4) its value is replaced as outside the window.
    const PcResult exact = pc_foster_principal(p.xm, p.ym, p.sigma_x, p.sigma_y, hbr);
    const double diff = std::fabs(gc - exact.pc);
    if (!(exact.pc > 0)) {  // below the double range: the log form is the adaptive one's
      r = exact;
      r.method = "elrod";
      r.terms = 0;
    } else if (std::isfinite(gc) && diff <= 1e-3 * exact.pc) {
      r.pc = gc;
      r.log10_pc = std::log10(r.pc);
      r.terms = order;
      r.abs_error = diff + exact.abs_error;
    } else {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "Gauss-Chebyshev (%d points) gives %.6g, %.3g times the accurate integral (a "
                    "feature narrower than its nodes): adaptive integral used",
                    order, gc, gc / exact.pc);
      r = exact;
      r.method = "elrod";
      r.terms = 0;
      r.warnings.push_back(buf);
    }
  }
  if (p.repaired) {
    r.covariance_repaired = true;
    r.warnings.push_back(kClippedWarning);
  }
  return r;
}

std::unique_ptr<PcMethod> make_elrod_method() {
  return std::make_unique<FunctionPcMethod>(
      "elrod",
      "2-D Pc by Gauss-Chebyshev quadrature (Elrod 2019; CARA PcCircle, 64 points by "
      "default)",
      [](const PcInput& in, const PcOptions& opt) {
        return pc_elrod(in.plane, in.hbr, opt.order > 1 ? opt.order : 64);
      },
      /*needs_states=*/false);
}

}  // namespace apsis::compute
