// compute/history/event_key.h: how the nightly job names and shards events. An event's id is
// built from its sanitised object designators and the TCA of its first CDM (never from free
// text such as object names), so it is a safe file name; its shard is a hash of the id that is
// the same on every machine and compiler (FNV-1a, not std::hash).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "compute/time/epoch.h"

namespace apsis::compute {

// A designator as a file-name part: ASCII letters, digits and '-' kept, everything else '_',
// at most 40 characters; "unknown" when nothing is left.
std::string sanitise_designator(std::string_view designator);

// "<primary>_<secondary>_<YYYYMMDDTHHMMSSZ>" of the TCA (whole seconds, truncated).
std::string event_id(std::string_view primary, std::string_view secondary, const Epoch& tca);

// 64-bit FNV-1a of the bytes (http://www.isthe.com/chongo/tech/comp/fnv/): stable across
// machines, unlike std::hash. No Debian library offers it; it is four lines.
uint64_t fnv1a_64(std::string_view bytes);

// The shard (0 .. count-1) an event id belongs to.
int shard_of(std::string_view event_id, int count);

// One CDM as the grouping sees it.
struct GroupingKey {
  std::string primary, secondary;  // object designators
  Epoch tca, creation_date;
};

// The grouping rule of group_into_events (same object pair; a CDM joins the first event, in
// order of creation, whose latest TCA is within tca_window_s of its own), CDMs taken by creation
// date (stable). Returns the events, each as the indices of its CDMs in creation order; events
// in order of their first CDM.
std::vector<std::vector<size_t>> group_keys(const std::vector<GroupingKey>& cdms,
                                            double tca_window_s);

}  // namespace apsis::compute
