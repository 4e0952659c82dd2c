// compute/assessment/usage_checks.h: when the 2-D Pc's assumptions break, as CARA's
// UsageViolationPc2D judges it, and which method apsis then recommends.
#pragma once
#include <string>
#include <vector>

#include "compute/pc/pc_method.h"

namespace apsis::compute {

struct UsageFlag {
  std::string name;  // "extended", "offset", "low_relative_velocity", ...
  double value = 0;  // the indicator [-] (or [m/s] for the velocity)
  double limit = 0;  // above it (below it for the velocity) the flag is raised
  bool raised = false;
  std::string note;  // one line for people
};

struct UsageChecks {
  std::vector<UsageFlag> flags;    // always the same flags, in a fixed order
  bool pc2d_valid = true;          // no flag that invalidates the 2-D Pc is raised
  std::string recommended_method;  // "foster", "hall3d" or "mc_twobody"
  std::string reason;              // why, in one line
  // Rectilinear encounter quantities (CARA's small-HBR limit): time of the smallest Mahalanobis
  // distance from TCA, its 1-sigma width, and the conjunction bounds [s].
  double t_min_s = 0, sigma_t_s = 0, t_begin_s = 0, t_end_s = 0;
  double period_min_s = 0;  // the shorter orbital period [s]
};

// CARA's rectilinear indicators (UsageViolationPc2D, cut-offs from its documentation):
// - extended  = min(1, 2 dtau / P_min) > 0.02: the encounter lasts too long for straight lines,
//   with dtau = sigma_t sqrt(2) erfcinv(gamma), gamma = 1e-16, sigma_t = 1 / sqrt(v' A^-1 v);
// - offset    = min(1, max(|T - dtau|, |T + dtau|) / P_min) > 0.01: it happens too far from TCA;
// - npd       : a position covariance (primary, secondary, relative) is not positive definite
//   and was clipped;
// plus apsis's own:
// - low_relative_velocity: below 100 m/s (CARA's METOP example at 66.8 m/s has a 2-D Pc 15
//   orders of magnitude below its 3-D Nc);
// - not_perpendicular: |cos| of the angle between miss and relative velocity above 0.01, i.e.
//   the states are not at TCA (apsis projects the miss, which moves them there linearly);
// - inaccurate: when a 3-D Nc is given, |Nc3D - Pc2D| / max(Nc3D, Pc2D) > 0.02 (CARA's cut-off).
// Recommended: foster when no flag but npd / not_perpendicular is raised, else hall3d (as
// CARA's PcMultiStep escalates to 3-D Nc), else mc_twobody when hall3d failed (nc3d NaN).
// `nc3d` < 0 means not computed.
UsageChecks check_usage(const PcInput& in, double pc2d, double nc3d = -1);

}  // namespace apsis::compute
