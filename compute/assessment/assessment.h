// compute/assessment/assessment.h: everything apsis computes about one event, the verdict
// against the decision thresholds, and its JSON form (the contract between stages).
#pragma once
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Decision thresholds on Pc [-]: below `yellow` green (no action), from `yellow` to `red`
// yellow (watch, refine), at or above `red` red (plan a manoeuvre).
struct Thresholds {
  double yellow = 1e-7;
  double red = 1e-4;
};

enum class Verdict { green, yellow, red };
const char* verdict_name(Verdict v);  // "green", "yellow", "red"

struct Assessment {
  Conjunction conjunction;
  Encounter encounter;
  std::map<std::string, PcResult> pc;  // by method name; "foster" always present
  std::string decision_method = "foster";  // the method the verdict is based on
  Thresholds thresholds;
  Verdict verdict = Verdict::green;
  std::vector<std::string> warnings;  // the CDM's, the geometry's and the methods', in order
};

// Runs the geometry and the Pc methods on an event. Throws InputError for events that have no
// encounter plane.
Assessment assess(const Conjunction& conjunction, const Thresholds& thresholds = {});

// The verdict for a Pc against the thresholds (NaN counts as red: it cannot be cleared).
Verdict verdict_for(double pc, const Thresholds& t);

nlohmann::json to_json(const Assessment& a);

}  // namespace apsis::compute
