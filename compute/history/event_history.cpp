#include "compute/history/event_history.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/conjunction/encounter.h"
#include "compute/pc/foster.h"
#include "compute/realism/realistic_box.h"

namespace apsis::compute {

namespace {
HistoryEntry entry_of(const Conjunction& c, const HistoryOptions& o) {
  HistoryEntry e;
  e.source = c.source;
  e.message_id = c.message_id;
  e.creation_date = c.creation_date;
  e.tca = c.tca;
  e.days_to_tca = c.tca.seconds_since(c.creation_date) / 86400.0;
  const Encounter enc = make_encounter(c);
  e.pc = pc_foster(enc.plane, c.hbr_m).pc;
  e.miss_m = enc.miss_distance_m;
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(enc.cov_plane_used);
  e.sigma_major_m = std::sqrt(std::max(es.eigenvalues()(1), 0.0));
  e.sigma_primary_m = std::sqrt(std::max(c.primary.cov_eci.topLeftCorner<3, 3>().trace(), 0.0));
  e.sigma_secondary_m = std::sqrt(std::max(c.secondary.cov_eci.topLeftCorner<3, 3>().trace(), 0.0));
  if (o.box) e.pc_box_max = summarize_box(make_scaled_encounter(c), *o.box).max.pc;
  return e;
}
}  // namespace

std::vector<EventHistory> group_into_events(const std::vector<Conjunction>& events,
                                            const HistoryOptions& o) {
  std::vector<const Conjunction*> sorted;
  for (const auto& c : events) sorted.push_back(&c);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Conjunction* a, const Conjunction* b) {
    return a->creation_date < b->creation_date;
  });
  // The events' CDMs first (by creation date), their entries after (an entry's box may come
  // from its whole event).
  std::vector<EventHistory> groups;
  std::vector<std::vector<const Conjunction*>> members;
  for (const Conjunction* c : sorted) {
    size_t g = groups.size();
    for (size_t k = 0; k < groups.size(); ++k) {
      const EventHistory& h = groups[k];
      if (h.primary == c->primary.designator && h.secondary == c->secondary.designator &&
          std::fabs(c->tca.seconds_since(h.tca)) < o.tca_window_s) {
        g = k;
        break;
      }
    }
    if (g == groups.size()) {
      groups.emplace_back();
      members.emplace_back();
      groups[g].primary = c->primary.designator;
      groups[g].secondary = c->secondary.designator;
      groups[g].primary_name = c->primary.name;
      groups[g].secondary_name = c->secondary.name;
    }
    groups[g].tca = c->tca;
    members[g].push_back(c);
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    HistoryOptions mine = o;
    if (o.box_from_series && members[g].size() >= 3) {
      std::vector<Conjunction> series;
      for (const Conjunction* c : members[g]) series.push_back(*c);
      mine.box = realistic_box_from_series(series).box;
    }
    for (const Conjunction* c : members[g]) groups[g].entries.push_back(entry_of(*c, mine));
    EventHistory& h = groups[g];
    const size_t n = h.entries.size();
    if (n < 2) {
      h.pc_trend = "single CDM";
      continue;
    }
    const double a = h.entries[n - 2].pc, b = h.entries[n - 1].pc;
    if (b > 1.5 * a) h.pc_trend = "rising";
    else if (a > 1.5 * b) h.pc_trend = "falling";
    else h.pc_trend = "steady";
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const EventHistory& a, const EventHistory& b) { return a.tca < b.tca; });
  return groups;
}

nlohmann::json to_json(const EventHistory& h) {
  nlohmann::json cdms = nlohmann::json::array();
  for (const auto& e : h.entries) {
    nlohmann::json j = {{"source", e.source},
                        {"message_id", e.message_id},
                        {"creation_date", e.creation_date.iso(3)},
                        {"tca", e.tca.iso(3)},
                        {"days_to_tca", e.days_to_tca},
                        {"pc", e.pc},
                        {"miss_m", e.miss_m},
                        {"sigma_major_m", e.sigma_major_m},
                        {"sigma_primary_m", e.sigma_primary_m},
                        {"sigma_secondary_m", e.sigma_secondary_m}};
    j["pc_box_max"] = e.pc_box_max ? nlohmann::json(*e.pc_box_max) : nlohmann::json();
    cdms.push_back(j);
  }
  return {{"primary", h.primary},
          {"secondary", h.secondary},
          {"primary_name", h.primary_name},
          {"secondary_name", h.secondary_name},
          {"tca", h.tca.iso(3)},
          {"count", h.entries.size()},
          {"pc_trend", h.pc_trend},
          {"cdms", cdms}};
}

}  // namespace apsis::compute
