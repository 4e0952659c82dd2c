// compute/assessment/assessment.h: everything apsis computes about one event, the usage checks,
// the verdict against the decision thresholds, and its JSON form (the contract between stages).
#pragma once
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compute/assessment/usage_checks.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Decision thresholds on Pc [-]: below `yellow` green (no action), from `yellow` to `red`
// yellow (watch, refine), at or above `red` red (plan a manoeuvre).
// CARA's four thresholds (spec 6.1, ICATAC 2016), all overridable per mission [-]: yellow (the
// analysis threshold, "merits operational attention"), red (remediation), post (the Pc a
// manoeuvre is sized to; T/10 as policy, not sourced) and screen (the manoeuvred orbit's
// re-screen; CARA makes it stricter than red, its value not retrieved: T_post here).
struct Thresholds {
  double yellow = 1e-7;
  double red = 1e-4;
  double post = 1e-5;
  double screen = 1e-5;
};

enum class Verdict { green, yellow, red };
const char* verdict_name(Verdict v);  // "green", "yellow", "red"

// The methods a briefing runs by default ("fast"): every analytic 2-D method (microseconds to a
// fraction of a millisecond each). hall3d and the Monte Carlo methods run when the usage checks
// call for them (escalation) or when asked by name or with "all".
const std::vector<std::string>& fast_pc_methods();

struct AssessOptions {
  // Method names to compute, "fast" (fast_pc_methods()) or "all"; foster is always computed.
  std::vector<std::string> methods = {"foster"};
  PcOptions pc;
  // When the usage checks recommend another method than foster, compute it too and decide on
  // it (as CARA's PcMultiStep escalates from 2-D Pc to 3-D Nc).
  bool escalate = true;
};

struct Assessment {
  Conjunction conjunction;
  Encounter encounter;
  PcInput input;
  std::vector<std::string> methods;    // names in the order computed and reported
  std::map<std::string, PcResult> pc;  // by method name; "foster" always present
  UsageChecks usage;
  std::string decision_method = "foster";  // the method the verdict is based on
  Thresholds thresholds;
  Verdict verdict = Verdict::green;
  std::vector<std::string> warnings;  // the CDM's, the geometry's and the methods', in order
};

// Runs the geometry, the usage checks and the Pc methods on an event. Throws InputError for
// events that have no encounter plane or an unknown method name.
Assessment assess(const Conjunction& conjunction, const Thresholds& thresholds = {},
                  const AssessOptions& options = {});

// The verdict for a Pc against the thresholds (NaN counts as red: it cannot be cleared).
Verdict verdict_for(double pc, const Thresholds& t);

nlohmann::json to_json(const Assessment& a);

}  // namespace apsis::compute
