#include "compute/history/event_key.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace apsis::compute {

std::string sanitise_designator(std::string_view designator) {
  std::string out;
  for (const char c : designator) {
    if (out.size() >= 40) break;
    const bool keep =
        (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
    out += keep ? c : '_';
  }
  // Only underscores (or nothing) says nothing about the object.
  if (out.find_first_not_of('_') == std::string::npos) return "unknown";
  return out;
}

std::string event_id(std::string_view primary, std::string_view secondary, const Epoch& tca) {
  const CalendarTime c = calendar_from_epoch(Epoch{tca.seconds, 0.0});
  char when[32];
  std::snprintf(when, sizeof when, "%04d%02d%02dT%02d%02d%02dZ", c.year, c.month, c.day, c.hour,
                c.minute, static_cast<int>(std::floor(c.second)));
  return sanitise_designator(primary) + "_" + sanitise_designator(secondary) + "_" + when;
}

uint64_t fnv1a_64(std::string_view bytes) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  for (const unsigned char b : bytes) {
    h ^= b;
    h *= 1099511628211ull;  // FNV-1a 64-bit prime
  }
  return h;
}

int shard_of(std::string_view id, int count) {
  return count <= 1 ? 0 : static_cast<int>(fnv1a_64(id) % static_cast<uint64_t>(count));
}

std::vector<std::vector<size_t>> group_keys(const std::vector<GroupingKey>& cdms,
                                            double tca_window_s) {
  std::vector<size_t> order(cdms.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return cdms[a].creation_date < cdms[b].creation_date;
  });
  std::vector<std::vector<size_t>> groups;
  std::vector<Epoch> latest_tca;
  // The events of each object pair, in order of creation: a CDM only ever joins one of its
  // own pair's, so the scan is over those (the rule is group_into_events' linear scan).
  std::map<std::pair<std::string, std::string>, std::vector<size_t>> by_pair;
  for (const size_t i : order) {
    const GroupingKey& c = cdms[i];
    std::vector<size_t>& mine = by_pair[{c.primary, c.secondary}];
    size_t g = groups.size();
    for (const size_t k : mine) {
      if (std::fabs(c.tca.seconds_since(latest_tca[k])) < tca_window_s) {
        g = k;
        break;
      }
    }
    if (g == groups.size()) {
      groups.emplace_back();
      latest_tca.push_back(c.tca);
      mine.push_back(g);
    }
    latest_tca[g] = c.tca;
    groups[g].push_back(i);
  }
  return groups;
}

}  // namespace apsis::compute
