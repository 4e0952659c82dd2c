#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "cli/nightly/nightly.h"
#include "compute/ccsds/cdm_inbox.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/history/event_key.h"
#include "report/brief/brief.h"
#include "report/nightly/summary.h"
#include "store/sha256.h"

namespace apsis::cli {

namespace fs = std::filesystem;

namespace {

// The TCA window of one event: the grouping of `apsis history` and `decide --history`
// (compute::HistoryOptions' default) [s].
const double kTcaWindowS = compute::HistoryOptions{}.tca_window_s;

int verdict_rank(const std::string& v) { return v == "red" ? 2 : v == "yellow" ? 1 : 0; }

// A good CDM of the inbox, as the grouping needs it.
struct NewCdm {
  store::CdmRecord record;
  compute::GroupingKey key;
};

// Where a new CDM's event is: the events of its pair (from the store, then as this run changes
// them), the first in order of creation whose latest TCA is within the window, as
// compute::group_keys decides for CDMs taken in creation order.
class EventAssigner {
 public:
  explicit EventAssigner(store::Store& s) : store_(s) {}

  std::string assign(const NewCdm& c) {
    std::vector<store::EventRecord>& events = of_pair(c.key.primary, c.key.secondary);
    const std::string tca = c.key.tca.iso(3), created = c.key.creation_date.iso(3);
    for (store::EventRecord& e : events) {
      const auto latest = compute::parse_epoch(e.tca);
      if (latest && std::fabs(c.key.tca.seconds_since(*latest)) < kTcaWindowS) {
        // Applying a CDM twice (a run killed between its event and its CDM records) changes
        // nothing: the latest TCA is the latest-created CDM's, the window its extremes.
        if (created >= e.last_seen) {
          e.tca = tca;
          e.last_seen = created;
        }
        e.first_seen = std::min(e.first_seen, created);
        e.tca_window_start = std::min(e.tca_window_start, tca);
        e.tca_window_end = std::max(e.tca_window_end, tca);
        touched_.insert({c.key.primary, c.key.secondary, e.event_id});
        return e.event_id;
      }
    }
    store::EventRecord e;
    const std::string base = compute::event_id(c.key.primary, c.key.secondary, c.key.tca);
    e.event_id = base;
    // Another event already has this id (same sanitised designators and TCA second, but a TCA
    // that drifted out of its window): number this one.
    for (int k = 2; taken(e.event_id); ++k) e.event_id = base + "-" + std::to_string(k);
    e.primary = c.key.primary;
    e.secondary = c.key.secondary;
    e.tca = e.tca_window_start = e.tca_window_end = tca;
    e.first_seen = e.last_seen = created;
    events.push_back(e);
    ids_.insert(e.event_id);
    touched_.insert({c.key.primary, c.key.secondary, e.event_id});
    return e.event_id;
  }

  // Every event this run created or changed.
  std::vector<store::EventRecord> touched() {
    std::vector<store::EventRecord> out;
    for (const auto& t : touched_) {
      for (const auto& e : pairs_.at({t.primary, t.secondary})) {
        if (e.event_id == t.id) out.push_back(e);
      }
    }
    return out;
  }

 private:
  struct Touched {
    std::string primary, secondary, id;
    bool operator<(const Touched& o) const {
      return std::tie(primary, secondary, id) < std::tie(o.primary, o.secondary, o.id);
    }
  };
  std::vector<store::EventRecord>& of_pair(const std::string& p, const std::string& s) {
    auto it = pairs_.find({p, s});
    if (it == pairs_.end()) {
      std::vector<store::EventRecord> events = store_.events_of_pair(p, s);
      // In order of creation (their first CDM), as group_keys scans them.
      std::stable_sort(events.begin(), events.end(),
                       [](const store::EventRecord& a, const store::EventRecord& b) {
                         return a.first_seen < b.first_seen;
                       });
      it = pairs_.emplace(std::make_pair(p, s), std::move(events)).first;
    }
    return it->second;
  }
  bool taken(const std::string& id) { return ids_.count(id) || store_.event(id).has_value(); }

  store::Store& store_;
  std::map<std::pair<std::string, std::string>, std::vector<store::EventRecord>> pairs_;
  std::set<std::string> ids_;
  std::set<Touched> touched_;
};

// Reads the inbox's new CDMs into the store: bad ones with their error, good ones attached to
// their events. Events are written before their CDMs, so a run killed in between leaves CDMs
// that the next run reads again (they are not recorded yet) and joins to the same events.
void intake(store::Store& st, const NightlyOptions& o, int64_t run_id, NightlyCounts& counts) {
  const std::vector<std::string> files = compute::find_cdm_files(o.inbox);
  counts.cdm_files = static_cast<int>(files.size());
  std::set<std::string> known = st.known_cdm_hashes();
  std::vector<NewCdm> good;
  std::vector<store::CdmRecord> bad;
  compute::CdmReadOptions ro;
  ro.lenient_units = o.event.lenient_units;
  for (const std::string& path : files) {
    std::string bytes;
    store::CdmRecord r;
    r.path = path;
    r.run_id = run_id;
    try {
      bytes = compute::read_input_file(path, compute::kMaxCdmBytes, "CDM");
    } catch (const InputError& e) {
      // Unreadable: keyed by its path, so that it is listed once however often it is seen.
      r.content_hash = store::sha256_hex("unreadable file: " + path);
      if (!known.insert(r.content_hash).second) continue;
      r.parse_status = "bad";
      r.error = e.what();
      bad.push_back(r);
      continue;
    }
    r.content_hash = store::sha256_hex(bytes);
    // Seen before (in the store, or earlier in this inbox under another name): not read again.
    if (!known.insert(r.content_hash).second) continue;
    try {
      const compute::Cdm cdm = compute::parse_cdm(bytes, path, ro);
      compute::ConjunctionOptions co;
      co.hbr_m = o.event.hbr_m;
      // The decided CDM needs a hard-body radius, as `apsis decide` does: built the same way.
      const compute::Conjunction c = compute::conjunction_from_cdm(cdm, co);
      if (o.since && c.creation_date < *o.since) {
        known.erase(r.content_hash);
        continue;
      }
      r.originator = cdm.originator;
      r.message_id = cdm.message_id;
      r.creation_date = c.creation_date.iso(3);
      good.push_back({r, {c.primary.designator, c.secondary.designator, c.tca, c.creation_date}});
    } catch (const InputError& e) {
      r.parse_status = "bad";
      r.error = e.what();
      bad.push_back(r);
    }
  }
  // Creation order (then path), as the grouping takes them.
  std::stable_sort(good.begin(), good.end(), [](const NewCdm& a, const NewCdm& b) {
    return a.key.creation_date < b.key.creation_date ||
           (a.key.creation_date == b.key.creation_date && a.record.path < b.record.path);
  });
  EventAssigner assigner(st);
  for (NewCdm& c : good) c.record.event_id = assigner.assign(c);
  for (const store::EventRecord& e : assigner.touched()) st.upsert_event(e);
  // Listed in the summary too; here so that a log shows them as they come.
  for (const store::CdmRecord& b : bad) std::fprintf(stderr, "bad CDM: %s\n", b.error.c_str());
  if (!bad.empty()) st.record_cdms(bad);
  // A good CDM is stored with its bytes: its event is decided from what was hashed and parsed
  // here, not from a path that may have changed or gone by then. The bytes are read again
  // (page-cached) rather than kept from the first pass, so a first night of 10^5 CDMs (about
  // 9 kB each) holds one chunk of them in memory, not all; a file whose bytes changed in between
  // is left for the next run, which sees it as a new CDM.
  constexpr size_t kCdmsPerChunk = 500;
  int recorded = static_cast<int>(bad.size());
  for (size_t from = 0; from < good.size(); from += kCdmsPerChunk) {
    std::vector<store::CdmRecord> chunk;
    for (size_t i = from; i < std::min(good.size(), from + kCdmsPerChunk); ++i) {
      store::CdmRecord r = good[i].record;
      try {
        r.content = compute::read_input_file(r.path, compute::kMaxCdmBytes, "CDM");
      } catch (const InputError&) {
        continue;  // gone since the first pass: nothing of it is recorded
      }
      if (store::sha256_hex(r.content) != r.content_hash) continue;
      chunk.push_back(std::move(r));
    }
    if (!chunk.empty()) st.record_cdms(chunk);
    recorded += static_cast<int>(chunk.size());
  }
  counts.new_cdms = recorded;
  counts.bad_cdms = static_cast<int>(bad.size());
}

// One event to decide: its id (its CDMs, with their bytes, are read from the store when its
// turn comes, so that the jobs of a big night do not hold every CDM at once).
struct EventJob {
  std::string event_id;
  int cdm_count = 0;  // its good CDMs
  // Only its outputs are missing (OUT emptied): laid out again from the stored decision.
  bool relayout_only = false;
};

std::string brief_rel(const std::string& id) { return "events/" + id + "/brief.pdf"; }
std::string row_rel(const std::string& id) { return "events/" + id + "/row.json"; }

// Temporary files a killed run left in an event's folder ("<name>.tmp-<pid>").
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& f : fs::directory_iterator(dir, ec)) {
    if (f.path().filename().string().find(".tmp-") != std::string::npos) fs::remove(f.path(), ec);
  }
}

// Progress: a line redrawn on a terminal (events done, rate, time left), else one plain line
// an event.
class Progress {
 public:
  Progress(size_t total, bool bar) : total_(total), bar_(bar) {
    start_ = std::chrono::steady_clock::now();
  }
  void done(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (!bar_) {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
      return;
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = s > 0 ? done_ / s : 0;
    const double left = rate > 0 ? (total_ - done_) / rate : 0;
    std::fprintf(stderr, "\r%zu/%zu events decided, %.1f events/s, %.0f s left   ", done_, total_,
                 rate, left);
    if (done_ == total_) std::fprintf(stderr, "\n");
  }

 private:
  size_t total_, done_ = 0;
  bool bar_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace

void parse_shard(const std::string& text, NightlyOptions& o) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw InputError("", 0, "--shard", "give I/N, e.g. 0/4");
  auto integer = [&](const std::string& s) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < 0 || v > 1000000) {
      throw InputError("", 0, "--shard", "'" + text + "' is not I/N with 0 <= I < N");
    }
    return static_cast<int>(v);
  };
  o.shards = integer(text.substr(slash + 1));
  const std::string index = text.substr(0, slash);
  if (index == "auto") {
    if (const char* k8s = std::getenv("JOB_COMPLETION_INDEX")) {
      o.shard = integer(k8s);
    } else if (const char* slurm = std::getenv("SLURM_ARRAY_TASK_ID")) {
      const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
      o.shard = integer(slurm) - (min ? integer(min) : 0);
    } else {
      throw InputError("", 0, "--shard",
                       "auto needs JOB_COMPLETION_INDEX (Kubernetes Indexed Job) or "
                       "SLURM_ARRAY_TASK_ID (Slurm job array)");
    }
  } else {
    o.shard = integer(index);
  }
  if (o.shards < 1 || o.shard >= o.shards) {
    throw InputError("", 0, "--shard", "'" + text + "' is not I/N with 0 <= I < N");
  }
}

NightlyCounts run_nightly(const NightlyOptions& o) {
  NightlyCounts counts;
  const std::string db =
      o.db.empty() ? "sqlite:" + (fs::path(o.out) / "nightly.db").string() : o.db;
  fs::create_directories(o.out);
  (void)o.event.thresholds();  // a bad threshold is a bad invocation, before any work
  const std::unique_ptr<store::Store> st = store::open_store(db);
  const bool sharded = o.shards > 1;
  const std::string label =
      sharded ? kShardRunLabel + std::to_string(o.shard) + "/" + std::to_string(o.shards)
              : std::string(kNightlyRunLabel);
  // One run a shard (or one unsharded run) at a time; the intake, which every shard does, one
  // at a time across them all.
  const auto run_lock = st->lock_run(label, o.lock_wait);
  int64_t run_id = 0;
  {
    const auto intake_lock = st->lock_run("nightly intake", std::chrono::minutes(30));
    // The run's start is dated like everything else: by SOURCE_DATE_EPOCH, else not at all
    // (the store orders runs by id).
    const char* sde = std::getenv("SOURCE_DATE_EPOCH");
    const std::string started =
        sde ? compute::epoch_from_unix(std::strtoll(sde, nullptr, 10)).iso(3) : "";
    run_id = st->begin_run(label, started);
    intake(*st, o, run_id, counts);
  }

  // The events of this shard that gained a CDM since their last decision, or lost an output.
  std::vector<EventJob> jobs;
  for (const store::EventSummary& e : st->events_with_latest_verdict()) {
    if (compute::shard_of(e.event.event_id, o.shards) != o.shard) continue;
    ++counts.events;
    if (e.cdm_count == 0) continue;
    // An event only gains CDMs, and its decision used the CDMs it had then: the decision is
    // the event's latest when it used as many CDMs as the event has. (The listing counts them,
    // so a rerun with nothing new asks nothing per event.)
    const bool fresh = e.latest && static_cast<int>(e.latest->cdm_hashes.size()) == e.cdm_count;
    if (fresh) {
      const bool wants_brief =
          verdict_rank(e.latest->verdict) >= verdict_rank(compute::verdict_name(o.min_verdict));
      const bool missing =
          !fs::exists(fs::path(o.out) / row_rel(e.event.event_id)) ||
          (wants_brief && !fs::exists(fs::path(o.out) / brief_rel(e.event.event_id)));
      if (!missing) continue;
    }
    jobs.push_back({e.event.event_id, e.cdm_count, fresh});
  }

  Progress progress(jobs.size(), o.progress_bar);
  std::mutex store_mutex;  // one connection, shared by the workers for their short writes
  std::atomic<size_t> next{0};
  std::atomic<int> decided{0}, briefed{0}, failed{0}, internal{0};
  const report::BriefOptions bo;
  auto work = [&]() {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      const EventJob& job = jobs[i];
      const fs::path dir = fs::path(o.out) / "events" / job.event_id;
      std::string line = "event " + job.event_id + ": ";
      try {
        remove_stale_temporaries(dir);
        std::string text;
        nlohmann::json dj;
        std::vector<store::CdmRecord> cdms;
        if (job.relayout_only) {
          std::lock_guard<std::mutex> lock(store_mutex);
          text = st->latest_decision(job.event_id)->decision_json;
        } else {
          {
            std::lock_guard<std::mutex> lock(store_mutex);
            cdms = st->cdms_of_event(job.event_id);
          }
          // Exactly `apsis decide LATEST --history CDM...`: the latest-created CDM decided on
          // the event's whole history, the history in path order (as a folder gives it).
          std::sort(cdms.begin(), cdms.end(),
                    [](const auto& a, const auto& b) { return a.path < b.path; });
          const store::CdmRecord* latest = &cdms.front();
          for (const auto& c : cdms) {
            if (c.creation_date > latest->creation_date ||
                (c.creation_date == latest->creation_date && c.path > latest->path)) {
              latest = &c;
            }
          }
          // From the bytes the intake hashed and stored. A CDM recorded before the store kept
          // bytes (schema 2, or a store written by an earlier apsis) is read from its path.
          auto text_of = [](const store::CdmRecord& c) {
            return CdmText{c.path, c.content.empty() ? compute::read_input_file(
                                                           c.path, compute::kMaxCdmBytes, "CDM")
                                                     : c.content};
          };
          std::vector<CdmText> history;
          for (const auto& c : cdms) history.push_back(text_of(c));
          const compute::Decision decision =
              decide_event(o.event, o.methods, text_of(*latest), history);
          text = compute::to_json(decision).dump(1, ' ', false,
                                                 nlohmann::json::error_handler_t::replace) +
                 "\n";
        }
        dj = nlohmann::json::parse(text);
        report::SummaryRow row = report::summary_row(dj, job.event_id);
        std::vector<store::OutputRecord> outputs;
        const bool brief =
            verdict_rank(row.verdict) >= verdict_rank(compute::verdict_name(o.min_verdict));
        std::error_code ec;
        if (brief) {
          const report::Brief b = report::make_brief(dj, bo, job.event_id);
          const fs::path pdf = fs::path(o.out) / brief_rel(job.event_id);
          write_file_atomically(pdf.string(), b.pdf);
          outputs.push_back(
              {job.event_id, "brief", brief_rel(job.event_id), store::sha256_hex(b.pdf), 0});
          row.brief = brief_rel(job.event_id);
          ++briefed;
        } else {
          // Fell below --min-verdict: an old briefing would show a decision that no longer holds.
          fs::remove(fs::path(o.out) / brief_rel(job.event_id), ec);
        }
        const std::string row_text = report::to_json(row).dump(1) + "\n";
        write_file_atomically((fs::path(o.out) / row_rel(job.event_id)).string(), row_text);
        outputs.push_back(
            {job.event_id, "row", row_rel(job.event_id), store::sha256_hex(row_text), 0});
        if (!job.relayout_only) {
          store::DecisionRecord r;
          r.event_id = job.event_id;
          r.decision_json = text;
          r.verdict = row.verdict;
          r.pc = std::isfinite(row.pc) ? row.pc : 0.0;
          r.method = row.method;
          // The summary reads this (a few hundred bytes), not the decision's JSON.
          r.summary_row = row_text;
          for (const auto& c : cdms) {
            r.computed_at = std::max(r.computed_at, c.creation_date);
            r.cdm_hashes.push_back(c.content_hash);
          }
          r.run_id = run_id;
          std::lock_guard<std::mutex> lock(store_mutex);
          st->commit_event_decision(r, outputs);
          ++decided;
        }
        line += row.verdict + " (" + std::to_string(job.cdm_count) + " CDMs" +
                (brief ? ", " + brief_rel(job.event_id) : std::string()) +
                (job.relayout_only ? ", outputs restored" : "") + ")";
      } catch (const InputError& e) {
        ++failed;
        line += std::string("not decided: ") + e.what();
        std::fprintf(stderr, "%s\n", line.c_str());
      } catch (const std::exception& e) {
        ++internal;
        line += std::string("internal error: ") + e.what();
        std::fprintf(stderr, "%s\n", line.c_str());
      }
      progress.done(line);
    }
  };
  const int n = std::max(1, std::min<int>(o.jobs, static_cast<int>(jobs.size())));
  std::vector<std::thread> threads;
  for (int k = 1; k < n; ++k) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  counts.decided = decided;
  counts.briefed = briefed;
  counts.failed = failed;
  counts.internal_errors = internal;

  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  st->complete_run(run_id,
                   sde ? compute::epoch_from_unix(std::strtoll(sde, nullptr, 10)).iso(3) : "");
  if (!sharded) write_nightly_summary(*st, o.out);
  return counts;
}

}  // namespace apsis::cli
