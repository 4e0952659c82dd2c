// store/record_checks.h: detail: checks both backends make before writing a record.
#pragma once
#include <cmath>
#include <string>

#include "store/store.h"

namespace apsis::store {

// SQLite would store a NaN Pc as NULL and PostgreSQL as 'NaN': refuse it in both, so the two
// backends never disagree about a decision.
inline void require_finite_pc(const DecisionRecord& d, const std::string& url) {
  if (!std::isfinite(d.pc))
    throw StoreError(url + ": the decision of event " + d.event_id + " has a non-finite Pc (" +
                     std::to_string(d.pc) + ")");
}

}  // namespace apsis::store
