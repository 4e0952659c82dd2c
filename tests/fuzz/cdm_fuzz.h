// tests/fuzz/cdm_fuzz.h: the body of the KVN and XML CDM targets: what `apsis pc --json` does
// with a file (read, build the event, Foster's Pc, the JSON), without the Monte Carlo
// escalation (its run time belongs to bench/, not to a fuzz iteration).
#pragma once
#include <nlohmann/json.hpp>
#include <string_view>

#include "compute/assessment/assessment.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "tests/fuzz/fuzz_input.h"

namespace apsis::fuzz {

inline void read_cdm_as_pc_does(std::string_view text) {
  const compute::Cdm cdm = compute::parse_cdm(text, "fuzz.cdm");
  compute::ConjunctionOptions co;
  // A CDM without an HBR comment is given one as `--hbr 10` would.
  if (!cdm.hbr_comment_m) co.hbr_m = 10.0;
  const compute::Conjunction c = compute::conjunction_from_cdm(cdm, co);
  compute::AssessOptions ao;
  ao.escalate = false;
  const compute::Assessment a = compute::assess(c, {}, ao);
  // The JSON of `apsis pc --json`: dump() throws on text that is not UTF-8 (issue 15 item 6).
  (void)compute::to_json(a).dump();
}

}  // namespace apsis::fuzz
