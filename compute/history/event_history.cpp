#include "compute/history/event_history.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "compute/conjunction/encounter.h"
#include "compute/history/event_key.h"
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

PcTrend pc_trend(const std::vector<HistoryEntry>& entries, double window_days) {
  PcTrend t;
  const size_t n_all = entries.size();
  if (n_all < 2) {
    t.text = "a single CDM: no trend";
    return t;
  }
  const Epoch& last = entries.back().creation_date;
  size_t first = n_all - 1;
  while (first > 0 && last.seconds_since(entries[first - 1].creation_date) <= window_days * 86400.0)
    --first;
  if (n_all - first < 3) first = n_all >= 3 ? n_all - 3 : 0;
  const size_t n = n_all - first;
  auto lg = [](double pc) { return pc > 1e-300 ? std::log10(pc) : -300.0; };
  t.n = static_cast<int>(n);
  t.span_days = last.seconds_since(entries[first].creation_date) / 86400.0;
  t.change_decades = lg(entries.back().pc) - lg(entries[first].pc);
  char buf[256];
  if (n < 3) {
    t.direction = "too few CDMs";
    std::snprintf(buf, sizeof buf,
                  "2 CDMs: too few for a trend (log10 Pc changed by %+.2f between them)",
                  t.change_decades);
    t.text = buf;
    return t;
  }
  // Ordinary least squares of y = log10 Pc on x = days since the fit's first CDM.
  double mx = 0, my = 0;
  std::vector<double> x(n), y(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = entries[first + i].creation_date.seconds_since(entries[first].creation_date) / 86400.0;
    y[i] = lg(entries[first + i].pc);
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) {
    t.direction = "no clear trend";
    t.text = "the recent CDMs share one creation date: no trend";
    return t;
  }
  t.slope = sxy / sxx;
  double sse = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = y[i] - my - t.slope * (x[i] - mx);
    sse += r * r;
  }
  const double se = n > 2 ? std::sqrt(sse / (n - 2) / sxx) : 0.0;
  const double tq =
      boost::math::quantile(boost::math::students_t(static_cast<double>(n - 2)), 0.975);
  t.slope_lo = t.slope - tq * se;
  t.slope_hi = t.slope + tq * se;
  t.direction = t.slope_lo > 0 ? "rising" : t.slope_hi < 0 ? "falling" : "no clear trend";
  std::snprintf(buf, sizeof buf,
                "%s over the last %d CDMs (%.2f d): log10 Pc slope %+.2f per day, 95 %% interval "
                "[%+.2f, %+.2f]",
                t.direction.c_str(), t.n, t.span_days, t.slope, t.slope_lo, t.slope_hi);
  t.text = buf;
  t.text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(t.text[0])));
  return t;
}

std::vector<EventHistory> group_into_events(const std::vector<Conjunction>& events,
                                            const HistoryOptions& o) {
  // The rule itself is group_keys' (the nightly job groups the store's CDMs with it too).
  std::vector<GroupingKey> keys;
  keys.reserve(events.size());
  for (const auto& c : events) {
    keys.push_back({c.primary.designator, c.secondary.designator, c.tca, c.creation_date});
  }
  std::vector<EventHistory> groups;
  std::vector<std::vector<const Conjunction*>> members;
  for (const std::vector<size_t>& g : group_keys(keys, o.tca_window_s)) {
    EventHistory& h = groups.emplace_back();
    const Conjunction& first = events[g.front()];
    h.primary = first.primary.designator;
    h.secondary = first.secondary.designator;
    h.primary_name = first.primary.name;
    h.secondary_name = first.secondary.name;
    h.tca = events[g.back()].tca;
    auto& m = members.emplace_back();
    for (const size_t i : g) m.push_back(&events[i]);
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<Conjunction> so_far;  // the event's CDMs created up to the current one
    for (const Conjunction* c : members[g]) {
      HistoryOptions mine = o;
      if (o.box_from_series) {
        so_far.push_back(*c);
        mine.box.reset();
        if (so_far.size() >= 3) mine.box = realistic_box_from_series(so_far).box;
      }
      groups[g].entries.push_back(entry_of(*c, mine));
    }
    EventHistory& h = groups[g];
    h.trend = pc_trend(h.entries, o.trend_window_days);
    h.pc_trend = h.trend.direction;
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
          {"trend",
           {{"direction", h.trend.direction},
            {"n", h.trend.n},
            {"span_days", h.trend.span_days},
            {"slope_log10_per_day", h.trend.slope},
            {"slope_95", {h.trend.slope_lo, h.trend.slope_hi}},
            {"change_decades", h.trend.change_decades},
            {"text", h.trend.text}}},
          {"cdms", cdms}};
}

}  // namespace apsis::compute
