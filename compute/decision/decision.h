// compute/decision/decision.h: everything the briefing says about one event, computed once: the
// assessment (geometry, every Pc, the usage checks), the scaled Pc (Kp-Ks map, dilution D1-D4,
// the realistic box), the covariance realism of the event's CDM history, the history's trend,
// and the final verdict with its reasons. The report only lays a Decision out; `apsis decide
// --json` prints the same object (to_json), and `apsis brief --decision FILE` renders it again.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/assessment/assessment.h"
#include "compute/history/event_history.h"
#include "compute/manoeuvre/trade_space.h"
#include "compute/realism/realistic_box.h"
#include "compute/scaling/kp_ks_map.h"

namespace apsis::compute {

// Version of the JSON form (to_json); compute/decision/decision.schema.json describes it. Raise it
// when a key changes meaning or goes away.
inline constexpr int kDecisionSchemaVersion = 1;

// One reason behind the verdict: the metric it used, its value, the threshold it was compared
// with, and what it did to the verdict.
struct DecisionReason {
  std::string metric;    // "pc", "pc_box_max", "scaled_pc_not_deciding", "d4", "trend", ...
  double value = 0;      // the metric's value [-] (NaN when it could not be computed)
  double threshold = 0;  // the threshold it was compared with [-] (NaN when none)
  std::string effect;    // "sets" (the nominal verdict), "raises", "keeps", "informs"
  std::string text;      // one sentence with the number, the threshold and the metric
};

// Pc against one sigma factor K with the others at 1, on a log grid (the briefing's curves).
struct ScaleCurves {
  std::vector<double> k;                                      // [-]
  std::vector<double> pc_combined, pc_primary, pc_secondary;  // [-]
};

struct DecisionOptions {
  Thresholds thresholds;
  AssessOptions assess;
  // The event's CDM history (the decided CDM may be among them): with 3 or more, both objects'
  // KS realism intervals give the realistic box; with 2 or more, the history and its trend.
  std::vector<Conjunction> history;
  // The mitigation trade space (spec 5.4) of a yellow or red event: on by default, on a grid
  // sized for a briefing (lead_nodes x 2 dv_nodes_per_sign), with the j2 STM.
  bool mitigation = true;
  int mitigation_lead_nodes = 40, mitigation_dv_nodes_per_sign = 24;
  double mitigation_max_dv_mps = 1.0;
};

struct Decision {
  int schema_version = kDecisionSchemaVersion;
  Assessment assessment;  // the nominal assessment (its verdict is the nominal verdict)
  // The scaled Pc is of the 2-D Pc (foster). It decides only when the 2-D Pc does: when the
  // usage checks send the event to hall3d or Monte Carlo, the map is shown but kept out of the
  // verdict, and `scaled_note` says so.
  bool scaled_decides = true;
  std::string scaled_note;
  KpKsMap map;
  ScaleCurves curves;
  std::string box_source;  // where the realistic box came from ("" when none is known)
  std::optional<RealisticBoxResult> realism;
  std::optional<EventHistory> history;
  Verdict nominal_verdict = Verdict::green;
  Verdict verdict =
      Verdict::green;  // the final verdict: nominal, raised (never lowered) by the box
  std::vector<DecisionReason> reasons;
  // The burn trade space of a yellow or red event, judged on the 2-D Pc over the same box; absent
  // for green events, when turned off, or when it cannot be computed (a warning says why).
  std::optional<TradeSpace> mitigation;
  std::vector<std::string> warnings;  // the assessment's and the scaled / realism stages'
};

// Decides one event. Throws InputError as assess() does.
Decision decide(const Conjunction& event, const DecisionOptions& options = {});

// Pc(K, K), Pc(K, 1), Pc(1, K) at n log-spaced K over [k_lo, k_hi] [-].
ScaleCurves scale_curves(const ScaledEncounter& enc, double k_lo = 0.1, double k_hi = 10,
                         int n = 161);

// The JSON form: schema_version, assessment (as `apsis pc --json`, plus `methods` in order),
// scaled (decides, note, map, curves, box_source), realism, history, verdict (level, nominal,
// reasons), mitigation (compute::to_json(TradeSpace) or null), warnings. Non-finite numbers are
// null. Described by compute/decision/decision.schema.json.
nlohmann::json to_json(const Decision& d);

}  // namespace apsis::compute
