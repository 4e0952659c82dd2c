// store/store.h: the nightly job's event store, one interface for its two backends (SQLite for
// one machine, PostgreSQL for a team or a cluster): CDM files seen (by content hash), the events
// they form, every decision taken on an event (with the CDMs it used), the outputs written for
// it, and the runs of the job. Both backends keep the same schema (store/schema.h) and
// migrations. Every write is one transaction; values are always bound parameters, so any bytes
// (non-UTF-8, quotes, NUL) in a path, an originator or an error come back unchanged.
#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace apsis::store {

// Dates are ISO 8601 UTC text of one fixed form chosen by the caller (e.g.
// "2026-12-17T07:00:00.000Z"): the store orders and compares them as text, so they must all have
// the same form. None is ever the wall clock of the store: they come from the CDMs or from
// SOURCE_DATE_EPOCH, so two runs over the same inbox store the same rows.

// One CDM file of the inbox, good or bad.
struct CdmRecord {
  std::string content_hash;   // SHA-256 of the file's bytes, 64 lower-case hex digits (the key)
  std::string path;           // as found in the inbox (any bytes)
  std::string originator;     // ORIGINATOR of the CDM ("" when it did not parse)
  std::string message_id;     // MESSAGE_ID ("" when it did not parse)
  std::string creation_date;  // CREATION_DATE, ISO ("" when it did not parse)
  std::string parse_status = "ok";  // "ok" | "bad"
  std::string error;                // "FILE:LINE: message" when bad, "" otherwise
  std::string event_id;             // the event it belongs to, "" when none (bad CDMs)
  std::int64_t run_id = 0;          // the run that recorded it, 0 when none
  // The file's bytes when the caller keeps them (history re-read from the store once the inbox
  // is emptied), "" when not kept (schema version 3).
  std::string content;
};

// One close approach: an object pair and a TCA window, grouping the successive CDMs about it.
struct EventRecord {
  std::string event_id;               // built from sanitised designators and the TCA
  std::string primary, secondary;     // object designators as in the CDMs (any bytes)
  std::string tca;                    // the latest CDM's TCA, ISO
  std::string tca_window_start;       // earliest TCA of its CDMs, ISO
  std::string tca_window_end;         // latest TCA of its CDMs, ISO
  std::string first_seen, last_seen;  // creation dates of its first and latest CDM, ISO
};

// One decision taken on an event (a new one each time the event gains CDMs; the latest counts).
struct DecisionRecord {
  std::int64_t decision_id = 0;  // assigned by the store (increasing); 0 before commit
  std::string event_id;
  std::string decision_json;  // compute::to_json(Decision).dump(), as written (any bytes)
  std::string verdict;        // "green" | "yellow" | "red"
  double pc = 0;              // the decision's Pc [-]
  std::string method;         // the Pc method that gave it, e.g. "foster"
  std::string computed_at;    // ISO, from the CDMs (latest creation date) or SOURCE_DATE_EPOCH
  std::vector<std::string> cdm_hashes;  // content hashes of the CDMs it used (must be recorded)
  std::int64_t run_id = 0;              // the run that took it, 0 when none
  // What the summary shows of it (report::to_json(SummaryRow) of the nightly job, briefing path
  // left out), "" when not kept (schema version 4). Filled by the listings too, unlike the JSON.
  std::string summary_row;
};

// One file written for an event (briefing PDF, ...). One row per (event, kind): a later
// decision's output replaces the earlier one.
struct OutputRecord {
  std::string event_id;
  std::string kind;              // e.g. "brief"
  std::string path;              // as written (any bytes)
  std::string sha256;            // of the file's bytes, hex
  std::int64_t decision_id = 0;  // the decision it shows (set by commit_event_decision)
};

// One run of the nightly job (or of one shard of it).
struct RunRecord {
  std::int64_t run_id = 0;
  std::string label;       // e.g. "shard 2/8" or "" (any bytes)
  std::string started_at;  // ISO, from SOURCE_DATE_EPOCH or the inbox, never the wall clock
  bool completed = false;
  std::string completed_at;  // ISO, "" until completed
};

// An event with what the summary shows of it.
struct EventSummary {
  EventRecord event;
  std::optional<DecisionRecord> latest;  // its latest decision, if any (cdm_hashes filled)
  int cdm_count = 0;                     // good CDMs of the event
};

// Raised when the run lock is held by another run and the wait ran out; what() says who holds
// it when known and what to do.
class StoreBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised for a failure of the database itself (I/O, constraint, connection); what() names the
// store and the statement's purpose. Input problems (a bad URL) are InputError instead.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Held while a run works on a store; released by its destructor, and by the operating system or
// the server when the process dies (kill -9 never leaves a stale lock).
class RunLock {
 public:
  virtual ~RunLock() = default;
};

class Store {
 public:
  virtual ~Store() = default;

  // The URL the store was opened with.
  virtual std::string url() const = 0;
  // The schema version of the database (store/schema.h's latest once migrated).
  virtual int schema_version() = 0;

  // --- CDM files
  virtual bool has_cdm(const std::string& content_hash) = 0;
  // Every recorded content hash, in one query (a rerun over a big inbox asks once, not once a
  // file: about 64 bytes a CDM).
  virtual std::set<std::string> known_cdm_hashes() = 0;
  // Inserts the CDM unless its hash is already recorded (then nothing changes). Returns whether
  // it was inserted.
  virtual bool record_cdm(const CdmRecord& cdm) = 0;
  // The same for many, in one transaction (an inbox of 10^5 files). Returns how many were new.
  virtual int record_cdms(const std::vector<CdmRecord>& cdms) = 0;
  virtual std::optional<CdmRecord> cdm(const std::string& content_hash) = 0;
  // Attaches a recorded CDM to an event (which must exist).
  virtual void set_cdm_event(const std::string& content_hash, const std::string& event_id) = 0;
  // The good CDMs of an event, ordered by creation date then hash.
  virtual std::vector<CdmRecord> cdms_of_event(const std::string& event_id) = 0;
  // Every bad CDM, ordered by path.
  virtual std::vector<CdmRecord> bad_cdms() = 0;

  // --- events
  // Inserts the event or replaces every field of the one with its id.
  virtual void upsert_event(const EventRecord& event) = 0;
  virtual std::optional<EventRecord> event(const std::string& event_id) = 0;
  // Events of one object pair (in this order), ordered by TCA: where a new CDM looks for its
  // event.
  virtual std::vector<EventRecord> events_of_pair(const std::string& primary,
                                                  const std::string& secondary) = 0;

  // --- decisions and outputs
  // Stores the decision, its CDM links and the outputs (each tied to this decision, replacing
  // the event's earlier output of that kind) in one transaction: on any failure nothing of it is
  // kept and StoreError is raised. Returns the decision's id.
  virtual std::int64_t commit_event_decision(const DecisionRecord& decision,
                                             const std::vector<OutputRecord>& outputs) = 0;
  virtual std::optional<DecisionRecord> latest_decision(const std::string& event_id) = 0;
  // Every decision of an event, oldest first (its history).
  virtual std::vector<DecisionRecord> decisions_of_event(const std::string& event_id) = 0;
  virtual std::vector<OutputRecord> outputs_of_event(const std::string& event_id) = 0;

  // --- listings for the summary
  // Every event with its latest decision (if any) and its number of good CDMs, by event id.
  virtual std::vector<EventSummary> events_with_latest_decision() = 0;
  // The same without the decisions' JSON (decision_json left empty): what a nightly run needs
  // to find the events that gained CDMs, and the summary's listing, without reading about 1 MB a
  // decision.
  virtual std::vector<EventSummary> events_with_latest_verdict() = 0;
  // For each event decided by then: the verdict of its latest decision taken in a run up to and
  // including `run_id` (decisions without a run are not counted). With the previous completed
  // run's id, this is what "new / escalated / de-escalated" compares against.
  virtual std::map<std::string, std::string> verdicts_as_of_run(std::int64_t run_id) = 0;

  // --- runs
  // Starts a run record (not completed) and returns its id.
  virtual std::int64_t begin_run(const std::string& label, const std::string& started_at) = 0;
  virtual void complete_run(std::int64_t run_id, const std::string& completed_at) = 0;
  virtual std::optional<RunRecord> run(std::int64_t run_id) = 0;
  // The completed run with the highest id below `before_run_id` (all runs when 0).
  virtual std::optional<RunRecord> last_completed_run(std::int64_t before_run_id = 0) = 0;

  // --- the run lock
  // Takes the lock named `scope` (e.g. "nightly", or "nightly shard 2/8" so shards run side by
  // side) on this store, waiting up to `timeout` (0: try once). Raises StoreBusy with a clear
  // message when another run holds it. Two locks of one scope are exclusive even within one
  // process (two Store objects).
  virtual std::unique_ptr<RunLock> lock_run(const std::string& scope,
                                            std::chrono::milliseconds timeout) = 0;
};

struct StoreOptions {
  // Migrate up to this schema version only (tests of migrations); 0: the latest.
  int target_version = 0;
  // How long a statement waits for another writer (SQLite busy timeout) [ms].
  int busy_timeout_ms = 30000;
};

// Opens (creating and migrating as needed) the store at `url`. The store may be shared between
// threads (its calls are serialized); for writes in parallel, open one per thread or process.
// URLs:
//   sqlite:FILE                    (FILE relative to the working folder, or absolute)
//   postgresql://[user@]host[:port]/dbname[?param=value...] or postgres://... (libpq URI)
// Raises InputError naming the URL for an unknown scheme or an empty file name, and StoreError
// when the database cannot be opened or is newer than this program's schema.
std::unique_ptr<Store> open_store(const std::string& url, const StoreOptions& options = {});

// Whether this build has the PostgreSQL backend (libpqxx found at configure time).
bool have_postgresql();

}  // namespace apsis::store
