#include "compute/pc/plausibility.h"

#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/constants.h"
#include "compute/pc/pc_methods.h"
#include "compute/pc/principal_plane.h"

namespace apsis::compute {

namespace {
constexpr double kLn10 = 2.30258509299404568402;

// Squared Mahalanobis distance of the disk's boundary point at angle phi.
double boundary_m2(const PrincipalPlane& p, double r, double phi) {
  const double dx = (r * std::cos(phi) - p.xm) / p.sigma_x;
  const double dy = (r * std::sin(phi) - p.ym) / p.sigma_y;
  return dx * dx + dy * dy;
}

double min_m2(const PrincipalPlane& p, double r) {
  if (std::hypot(p.xm, p.ym) <= r) return 0.0;  // the mean is inside the disk
  // The distance along the circle has at most two local minima (an ellipse and a circle meet
  // in at most four points); a 90-point scan brackets the global one, Brent (Boost.Math) refines.
  constexpr int kScan = 90;
  int best = 0;
  double best_v = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kScan; ++k) {
    const double v = boundary_m2(p, r, 2 * kPi * k / kScan);
    if (v < best_v) {
      best_v = v;
      best = k;
    }
  }
  // Brent between the scan neighbours of the best node; half the mantissa's bits is all a
  // minimiser can resolve in the angle, and the squared distance is then exact to ~1e-16.
  std::uintmax_t iterations = 100;
  const auto m = boost::math::tools::brent_find_minima(
      [&](double phi) { return boundary_m2(p, r, phi); }, 2 * kPi * (best - 1) / kScan,
      2 * kPi * (best + 1) / kScan, std::numeric_limits<double>::digits / 2, iterations);
  return std::min(best_v, m.second);
}
}  // namespace

double min_mahalanobis_to_disk(const EncounterPlane& plane, double hbr) {
  const PrincipalPlane p = principal_plane(plane, hbr);
  if (!p.usable) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(min_m2(p, std::max(hbr, 0.0)));
}

PcResult plausibility_of_collision(const EncounterPlane& plane, double hbr) {
  PcResult r;
  r.method = "plausibility";
  const PrincipalPlane p = principal_plane(plane, hbr);
  if (!p.usable) {
    r.pc = r.log10_pc = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back("the encounter-plane covariance has no positive eigenvalue");
    return r;
  }
  const double m2 = min_m2(p, std::max(hbr, 0.0));
  r.pc = std::exp(-0.5 * m2);
  r.log10_pc = -0.5 * m2 / kLn10;
  if (p.repaired) {
    r.covariance_repaired = true;
    r.warnings.push_back(kClippedWarning);
  }
  return r;
}

std::unique_ptr<PcMethod> make_plausibility_method() {
  return std::make_unique<FunctionPcMethod>(
      "plausibility",
      "plausibility of collision exp(-m_min^2/2), m_min the Mahalanobis distance to the "
      "disk (Balch, Martin, Ferson 2019); not a probability",
      plausibility_of_collision);
}

}  // namespace apsis::compute
