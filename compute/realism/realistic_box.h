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

// The box an event is judged on (the decision's and the manoeuvre trade space's): both objects'
// 95 % KS intervals from the event's CDM history when it has 3 or more CDMs, else the CDM's
// CSCALE_FACTOR_MIN/MAX, else none. A history the realism test cannot use falls back to the CDM's
// factors with a note.
struct EventBox {
  std::optional<RealisticBox> box;
  std::string source;                         // "" when none is known
  std::optional<RealisticBoxResult> realism;  // the history's realism result, when tested
  std::vector<std::string> notes;
};
EventBox event_box(const Conjunction& event, const std::vector<Conjunction>& history);

}  // namespace apsis::compute
