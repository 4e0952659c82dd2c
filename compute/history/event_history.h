// compute/history/event_history.h: the "middle man" view of many CDMs: grouped by event (the same
// object pair, TCAs within a window), ordered by creation date, with what an analyst follows as
// TCA approaches: the nominal Pc, the realistic box's maximum, the miss distance and the size of
// the covariance.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/scaling/kp_ks_map.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

struct HistoryEntry {
  std::string source;  // CDM file
  std::string message_id;
  Epoch creation_date, tca;
  double days_to_tca = 0;            // TCA - creation date [d]
  double pc = 0;                     // nominal 2-D Pc (foster) [-]
  std::optional<double> pc_box_max;  // maximum over the realistic box, when one is known [-]
  double miss_m = 0;                 // miss distance [m]
  double sigma_major_m = 0;          // sqrt of the combined plane covariance's major eigenvalue [m]
  double sigma_primary_m = 0, sigma_secondary_m = 0;  // sqrt(trace) of each position cov [m]
};

// The trend of log10 Pc over the recent CDMs (those created within `window_days` of the latest,
// at least 3 when the history has them): the least-squares slope against creation time with its
// two-sided 95 % Student-t interval. "rising" or "falling" only when the interval excludes 0;
// fewer than 3 CDMs give no trend (two points cannot tell a trend from noise).
struct PcTrend {
  std::string direction =
      "single CDM";      // rising | falling | no clear trend | too few CDMs | single CDM
  int n = 0;             // CDMs in the fit [-]
  double span_days = 0;  // creation-date span of those CDMs [d]
  double slope = 0, slope_lo = 0, slope_hi = 0;  // d log10 Pc / d t and its 95 % interval [1/d]
  double change_decades = 0;  // log10 Pc of the latest minus the first CDM of the fit [-]
  std::string text;           // one sentence with the measure
};

// log10 Pc of an entry, floored at -300 (Pc 0 from underflow or no area counts as 1e-300) [-].
PcTrend pc_trend(const std::vector<HistoryEntry>& entries, double window_days = 1.0);

struct EventHistory {
  std::string primary, secondary;  // object designators
  std::string primary_name, secondary_name;
  Epoch tca;                          // the latest CDM's TCA
  std::vector<HistoryEntry> entries;  // by creation date, oldest first
  PcTrend trend;                      // of the recent CDMs' Pc
  std::string pc_trend;               // trend.direction, kept for the old JSON key
};

struct HistoryOptions {
  double tca_window_s = 600;        // TCAs of one event differ by less than this [s]
  std::optional<RealisticBox> box;  // when given, each CDM's Pc maximum over it is computed
  // Instead of one box for all: each CDM's own box from the CDMs of its event created up to it
  // (both objects' KS intervals, compute/realism/realistic_box.h), from the third CDM on: a
  // CDM's box never uses CDMs that came later.
  bool box_from_series = false;
  double trend_window_days = 1.0;  // the recent CDMs the trend is fitted on [d]
};

// Groups events by (primary, secondary designators) and TCA (a CDM joins the group whose latest
// TCA is within the window), each ordered by creation date; groups ordered by TCA.
std::vector<EventHistory> group_into_events(const std::vector<Conjunction>& events,
                                            const HistoryOptions& options = {});

nlohmann::json to_json(const EventHistory& h);

}  // namespace apsis::compute
