// compute/decision/decision.h: everything the briefing says about one event, computed once: the
// assessment (geometry, every Pc, the usage checks), the scaled Pc (Kp-Ks map, dilution D1-D4,
// the realistic box), the covariance realism of the event's CDM history, the history's trend,
// and the final verdict with its reasons. The report only lays a Decision out; `apsis decide
// --json` prints the same object (to_json), and `apsis brief --decision FILE` renders it again.
#pragma once
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/assessment/assessment.h"
#include "compute/assessment/collision_consequence.h"
#include "compute/assessment/od_quality.h"
#include "compute/history/event_history.h"
#include "compute/manoeuvre/trade_space.h"
#include "compute/realism/realistic_box.h"
#include "compute/scaling/kp_ks_map.h"

namespace apsis::compute {

// Version of the JSON form (to_json); compute/decision/decision.schema.json describes it. Raise it
// when a key changes meaning or goes away.
// 2: adds facts, od_quality and consequence (the briefing needs them, so a version-1 file
// cannot be laid out).
inline constexpr int kDecisionSchemaVersion = 2;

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

// What the top of the briefing states about the event and its message (spec 6.2 item 1): time
// to TCA and the CDM's age as of a stated instant (never the wall clock: the same input gives
// the same briefing), the number of CDMs of the event, the CDM's screening volume, its
// emergency comments, and who can manoeuvre.
struct EventFacts {
  Epoch as_of;               // the instant the times are counted from
  std::string as_of_source;  // "the CDM's CREATION_DATE", "SOURCE_DATE_EPOCH", ...
  double time_to_tca_s = 0;  // TCA - as_of [s]
  double cdm_age_s = 0;      // as_of - the CDM's CREATION_DATE [s]
  int cdm_count = 1;         // CDMs known of this event (the decided one included) [-]
  std::string screen_volume_frame, screen_volume_shape;
  std::optional<Vector3d> screen_volume_m;  // SCREEN_VOLUME_X/Y/Z [m]
  std::optional<Epoch> start_screen_period, stop_screen_period, screen_entry_time, screen_exit_time;
  // Comments of the message that mention an emergency ("MEETS EMERGENCY CRITERIA"), each as
  // "line N: text".
  std::vector<std::string> emergency_comments;
  std::string maneuverable_text;  // one sentence from both objects' MANEUVERABLE
};

struct DecisionOptions {
  Thresholds thresholds;
  // The instant the briefing counts time to TCA and the CDM's age from (the CLI gives
  // SOURCE_DATE_EPOCH here); absent, the latest CREATION_DATE among the event's CDMs.
  std::optional<Epoch> as_of;
  std::string as_of_source = "SOURCE_DATE_EPOCH";
  // Masses for the collision consequence [kg]; each overrides the CDM's MASS.
  std::optional<double> mass_primary_kg, mass_secondary_kg;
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
  EventFacts facts;
  // Each object's OD quality as CARA judges it (primary, secondary); absent when the event did
  // not come from a CDM.
  std::array<std::optional<OdQuality>, 2> od_quality;
  CollisionConsequence consequence;   // of a collision at this event's relative speed
  std::vector<std::string> warnings;  // the assessment's and the scaled / realism stages'
};

// Decides one event. Throws InputError as assess() does.
Decision decide(const Conjunction& event, const DecisionOptions& options = {});

// Pc(K, K), Pc(K, 1), Pc(1, K) at n log-spaced K over [k_lo, k_hi] [-].
ScaleCurves scale_curves(const ScaledEncounter& enc, double k_lo = 0.1, double k_hi = 10,
                         int n = 161);

// The JSON form: schema_version, assessment (as `apsis pc --json`, plus `methods` in order),
// facts, od_quality (primary, secondary: each to_json(OdQuality) or null), consequence,
// scaled (decides, note, map, curves, box_source), realism, history, verdict (level, nominal,
// reasons), mitigation (compute::to_json(TradeSpace) or null), warnings. Non-finite numbers are
// null. Described by compute/decision/decision.schema.json.
nlohmann::json to_json(const Decision& d);

}  // namespace apsis::compute
