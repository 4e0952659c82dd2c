// compute/realism/realistic_box.h: the realistic box of the Kp-Ks map (spec 2.3 D4, 3.8): each
// object's (1 - alpha) sigma-scale interval from the event's CDM history, or the CDM's own
// CSCALE_FACTOR_MIN / MAX.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/realism/mahalanobis_samples.h"
#include "compute/realism/scale_interval.h"
#include "compute/scaling/kp_ks_map.h"

namespace apsis::compute {

struct RealisticBoxResult {
  std::optional<RealisticBox> box;
  std::string source;  // "CDM history (19 CDMs, KS, alpha 0.05)", "CSCALE_FACTOR_MIN/MAX", ...
  std::optional<ScaleInterval> primary, secondary;  // the realism results behind it
  std::vector<std::string> notes;  // why an object's range fell back to 1 (k = 1), and so on
};

// From a CDM series of one event (>= 3 CDMs for a sample of 2): both objects' intervals. An
// object whose interval is inconsistent (k_min > k_max) keeps its factor at 1 and a note says
// why.
RealisticBoxResult realistic_box_from_series(const std::vector<Conjunction>& series,
                                             const ScaleIntervalOptions& options = {});

// From CSCALE_FACTOR_MIN/MAX of the event itself (applied to both objects), when present.
std::optional<RealisticBox> realistic_box_from_cdm(const Conjunction& c);

}  // namespace apsis::compute
