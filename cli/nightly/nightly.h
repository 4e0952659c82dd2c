// cli/nightly/nightly.h: the nightly report job (`apsis nightly`, `apsis nightly-summary`): an
// inbox of CDMs in; every event's decision in the store (store/store.h) and its briefing out;
// one summary for the shift. It only orchestrates: the CDM reader, the grouping of
// compute/history, `apsis decide --history`'s decision (decide_event), the briefing of
// report/brief and the summary of report/nightly do the work. docs/nightly.md is the manual.
#pragma once
#include <chrono>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "compute/time/epoch.h"
#include "store/store.h"

namespace apsis::cli {

struct NightlyOptions {
  std::string inbox;          // folder of CDMs (searched recursively)
  std::string out;            // output folder: events/<id>/brief.pdf, summary.*
  std::string db;             // store URL (store::open_store); default sqlite:OUT/nightly.db
  int jobs = 1;               // events decided at once (threads)
  int shard = 0, shards = 1;  // this worker takes the events whose id hashes to shard
  std::optional<compute::Epoch> since;  // CDMs created before this are left in the inbox, unread
  compute::Verdict min_verdict = compute::Verdict::yellow;  // events briefed from this verdict
  EventOptions event;     // --hbr, --lenient-units and the thresholds (path unused)
  MethodOptions methods;  // as `apsis decide`: "fast"
  std::chrono::milliseconds lock_wait{0};  // how long to wait for another run's lock
  bool progress_bar = false;               // a progress line (a terminal) instead of a log line
};

struct NightlyCounts {
  int cdm_files = 0;        // found in the inbox
  int new_cdms = 0;         // not seen before (good and bad)
  int bad_cdms = 0;         // of the new ones, those that could not be read
  int events = 0;           // events of this shard
  int decided = 0;          // events decided in this run
  int briefed = 0;          // briefings written in this run
  int failed = 0;           // events whose decision failed (an InputError: listed, not fatal)
  int internal_errors = 0;  // events that failed otherwise (exit 1)
};

// One run. Throws InputError for a bad invocation (no inbox, bad store URL), StoreBusy when
// another run holds the lock past lock_wait. An unsharded run also writes the summary.
NightlyCounts run_nightly(const NightlyOptions& options);

// summary.pdf, summary.json and events.csv of OUT from the store (after all shards, or at the
// end of an unsharded run). Returns the number of events listed.
int write_nightly_summary(store::Store& store, const std::string& out);

// The label of the runs that count as a completed nightly for "what changed" (an unsharded
// run, or the summary after the shards), and the prefix of a shard's run label.
inline constexpr const char* kNightlyRunLabel = "nightly";
inline constexpr const char* kSummaryRunLabel = "nightly summary";
inline constexpr const char* kShardRunLabel = "nightly shard ";

// "I/N" (or "auto/N": I from JOB_COMPLETION_INDEX, else SLURM_ARRAY_TASK_ID minus
// SLURM_ARRAY_TASK_MIN) into options.shard and options.shards; InputError naming --shard.
void parse_shard(const std::string& text, NightlyOptions& options);

}  // namespace apsis::cli
