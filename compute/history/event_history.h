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
  double days_to_tca = 0;          // TCA - creation date [d]
  double pc = 0;                   // nominal 2-D Pc (foster) [-]
  std::optional<double> pc_box_max;  // maximum over the realistic box, when one is known [-]
  double miss_m = 0;               // miss distance [m]
  double sigma_major_m = 0;        // sqrt of the combined plane covariance's major eigenvalue [m]
  double sigma_primary_m = 0, sigma_secondary_m = 0;  // sqrt(trace) of each position cov [m]
};

struct EventHistory {
  std::string primary, secondary;  // object designators
  std::string primary_name, secondary_name;
  Epoch tca;                       // the latest CDM's TCA
  std::vector<HistoryEntry> entries;  // by creation date, oldest first
  // The trend of the latest CDM against the one before: "rising", "falling", "steady" (within a
  // factor 1.5) or "single CDM".
  std::string pc_trend;
};

struct HistoryOptions {
  double tca_window_s = 600;  // TCAs of one event differ by less than this [s]
  std::optional<RealisticBox> box;  // when given, each CDM's Pc maximum over it is computed
  // Instead of one box for all: each event's own box from its CDMs (both objects' KS intervals,
  // compute/realism/realistic_box.h), for events of 3 or more CDMs.
  bool box_from_series = false;
};

// Groups events by (primary, secondary designators) and TCA (a CDM joins the group whose latest
// TCA is within the window), each ordered by creation date; groups ordered by TCA.
std::vector<EventHistory> group_into_events(const std::vector<Conjunction>& events,
                                            const HistoryOptions& options = {});

nlohmann::json to_json(const EventHistory& h);

}  // namespace apsis::compute
