// `apsis nightly INBOX -o OUT [--db URL] [--jobs N] [--shard I/N] [--since DATE]
// [--min-verdict yellow]` and `apsis nightly-summary --db URL -o OUT` (docs/nightly.md).
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "cli/nightly/nightly.h"
#include "compute/core/input_error.h"

namespace apsis::cli {

namespace {
struct NightlyArgs {
  NightlyOptions o;
  std::string shard, since, min_verdict = "yellow";
  double lock_wait_s = 0;
  bool progress = false, no_progress = false;
};
struct SummaryArgs {
  std::string db, out;
};

int store_busy(const store::StoreBusy& e) {
  std::fprintf(stderr, "apsis: %s\n", e.what());
  return 1;
}
}  // namespace

std::function<int()> add_nightly_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "nightly", "the nightly job: decide every event of an inbox of CDMs, brief, summarise");
  auto a = std::make_shared<NightlyArgs>();
  sub->add_option("INBOX", a->o.inbox, "folder of CDMs (KVN or XML, searched recursively)")
      ->required();
  sub->add_option("-o,--output", a->o.out, "output folder")->required();
  sub->add_option("--db", a->o.db,
                  "store: sqlite:FILE or postgresql://[user@]host[:port]/db (default "
                  "sqlite:OUT/nightly.db)");
  sub->add_option("--jobs", a->o.jobs, "events decided at once (threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  sub->add_option("--shard", a->shard,
                  "I/N: take the events whose id hashes to I (FNV-1a mod N); auto/N takes I from "
                  "JOB_COMPLETION_INDEX or SLURM_ARRAY_TASK_ID. A sharded run writes no summary: "
                  "run nightly-summary after the last shard");
  sub->add_option("--since", a->since,
                  "leave CDMs created before this date (UTC, ISO) unread in the inbox");
  sub->add_option("--min-verdict", a->min_verdict, "brief events from this verdict on")
      ->capture_default_str()
      ->check(CLI::IsMember({"green", "yellow", "red"}));
  sub->add_option("--lock-wait", a->lock_wait_s,
                  "seconds to wait for another run of the same store (and shard) to finish; "
                  "0 refuses at once")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--progress", a->progress, "a progress line even when stderr is no terminal");
  sub->add_flag("--no-progress", a->no_progress, "one log line an event even on a terminal");
  a->o.event.add_to(*sub, true, false);
  a->o.methods.add_to(*sub, "fast");
  sub->footer(
      "Example: apsis nightly inbox/ -o out/ --jobs 2\n"
      "         apsis nightly inbox/ -o out/ --db postgresql://apsis@db/apsis --shard auto/8\n"
      "         apsis nightly-summary --db postgresql://apsis@db/apsis -o out/\n"
      "Exit codes: 0 the run completed (bad CDMs are listed in the summary), 2 bad invocation, "
      "1 internal error or another run holds the store's lock.");
  return [a, sub]() {
    NightlyOptions o = a->o;
    if (!o.event.path.empty()) {
      throw InputError("", 0, "nightly", "unexpected argument '" + o.event.path + "'");
    }
    if (!a->shard.empty()) parse_shard(a->shard, o);
    if (!a->since.empty()) {
      std::string why;
      o.since = compute::parse_epoch(a->since, &why);
      if (!o.since) throw InputError("", 0, "--since", "not a date: " + why);
    }
    o.min_verdict = a->min_verdict == "red"     ? compute::Verdict::red
                    : a->min_verdict == "green" ? compute::Verdict::green
                                                : compute::Verdict::yellow;
    o.lock_wait = std::chrono::milliseconds(static_cast<int64_t>(a->lock_wait_s * 1000));
    o.progress_bar = !a->no_progress && (a->progress || ::isatty(STDERR_FILENO));
    try {
      const NightlyCounts c = run_nightly(o);
      std::printf(
          "nightly: %d CDM files (%d new, %d bad), %d events%s, %d decided, %d briefed, %d not "
          "decided\n",
          c.cdm_files, c.new_cdms, c.bad_cdms, c.events,
          o.shards > 1
              ? (" in shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards)).c_str()
              : "",
          c.decided, c.briefed, c.failed + c.internal_errors);
      return c.internal_errors > 0 ? 1 : 0;
    } catch (const store::StoreBusy& e) {
      return store_busy(e);
    }
  };
}

std::function<int()> add_nightly_summary_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "nightly-summary",
      "summary.pdf, summary.json and events.csv from the store (after every shard has run)");
  auto a = std::make_shared<SummaryArgs>();
  sub->add_option("--db", a->db, "store: sqlite:FILE or postgresql://...")->required();
  sub->add_option("-o,--output", a->out, "output folder (the shards' OUT)")->required();
  return [a]() {
    const std::unique_ptr<store::Store> st = store::open_store(a->db);
    try {
      // One summary at a time, and a run of its own: the next night's changes compare with it.
      const auto lock = st->lock_run("nightly summary", std::chrono::minutes(5));
      const char* sde = std::getenv("SOURCE_DATE_EPOCH");
      const std::string when =
          sde ? compute::epoch_from_unix(std::strtoll(sde, nullptr, 10)).iso(3) : "";
      const int64_t run = st->begin_run(kSummaryRunLabel, when);
      const int n = write_nightly_summary(*st, a->out);
      st->complete_run(run, when);
      std::printf("nightly-summary: %d events\n", n);
      return 0;
    } catch (const store::StoreBusy& e) {
      return store_busy(e);
    }
  };
}

}  // namespace apsis::cli
