// Store speed: recording 10,000 CDM rows and committing 2,000 event decisions (each with its
// event, 5 CDM links and a briefing output), on SQLite (a file in /tmp, WAL) and on PostgreSQL
// (a throwaway local cluster on a unix socket, tests/support/postgres_server.h; skipped when it
// cannot start). SQLite's batch of CDMs is the baseline: the program prints each figure as a
// ratio to it, measured in the same process.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "store/sha256.h"
#include "store/store.h"
#include "tests/support/postgres_server.h"

namespace {
using namespace apsis::store;
namespace fs = std::filesystem;

constexpr int cdm_rows = 10000;
constexpr int decisions = 2000;
constexpr int cdms_per_decision = 5;

// A fresh, empty store of the backend (0 SQLite, 1 PostgreSQL), or nullptr when PostgreSQL
// cannot start here.
std::unique_ptr<Store> fresh_store(int backend) {
  static int n = 0;
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(n++);
  if (backend == 0) {
    const fs::path dir = fs::temp_directory_path() / ("apsis-store-bench-" + tag);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return open_store("sqlite:" + (dir / "store.db").string());
  }
  if (!have_postgresql()) return nullptr;
  auto* server = apsis::test::PostgresServer::instance();
  if (!server) return nullptr;
  server->psql("CREATE SCHEMA b" + tag);
  return open_store(server->url("b" + tag));
}

std::vector<CdmRecord> cdm_batch(int count, const std::string& event_of_all = "") {
  std::vector<CdmRecord> out(count);
  for (int i = 0; i < count; ++i) {
    auto& c = out[i];
    c.content_hash = sha256_hex("cdm " + std::to_string(i));
    c.path = "inbox/2026-12-17/cdm_" + std::to_string(i) + ".kvn";
    c.originator = "CSpOC";
    c.message_id = "MSG-" + std::to_string(i);
    c.creation_date = "2026-12-16T00:00:00.000Z";
    c.event_id = event_of_all.empty() ? "" : event_of_all + std::to_string(i / cdms_per_decision);
  }
  return out;
}

std::map<std::string, double>& seconds() {
  static std::map<std::string, double> s;
  return s;
}

const char* backend_name(int b) { return b == 0 ? "sqlite" : "postgresql"; }

// 10,000 CDM rows in one transaction (record_cdms), or one transaction each (record_cdm).
void BM_RecordCdms(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  const bool batch = state.range(1) == 1;
  const auto rows = cdm_batch(cdm_rows);
  double total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto s = fresh_store(backend);
    if (!s) {
      state.SkipWithError(
          ("PostgreSQL could not start: " + apsis::test::PostgresServer::why_not()).c_str());
      return;
    }
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    if (batch) {
      benchmark::DoNotOptimize(s->record_cdms(rows));
    } else {
      for (const auto& c : rows) benchmark::DoNotOptimize(s->record_cdm(c));
    }
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.SetLabel(std::string(backend_name(backend)) + (batch ? ", one transaction" : ", one each"));
  state.counters["rows_per_s"] =
      benchmark::Counter(cdm_rows, benchmark::Counter::kIsIterationInvariantRate);
  seconds()[std::string("10000 CDMs, ") + backend_name(backend) +
            (batch ? ", one transaction" : ", a transaction each")] =
      total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RecordCdms)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// 2,000 decisions, each: upsert its event, then commit the decision with 5 CDM links and one
// output (two transactions, as the nightly job does per event).
void BM_CommitDecisions(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  const auto rows = cdm_batch(decisions * cdms_per_decision, "E");
  const std::string json(4000, 'j');  // about the size of a Decision's JSON [bytes]
  double total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto s = fresh_store(backend);
    if (!s) {
      state.SkipWithError("PostgreSQL could not start");
      return;
    }
    for (int e = 0; e < decisions; ++e)
      s->upsert_event({"E" + std::to_string(e), "12345", std::to_string(e),
                       "2026-12-18T00:00:00.000Z", "2026-12-18T00:00:00.000Z",
                       "2026-12-18T00:00:00.000Z", "2026-12-15T00:00:00.000Z",
                       "2026-12-16T00:00:00.000Z"});
    s->record_cdms(rows);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    for (int e = 0; e < decisions; ++e) {
      const std::string id = "E" + std::to_string(e);
      s->upsert_event({id, "12345", std::to_string(e), "2026-12-18T00:00:00.000Z",
                       "2026-12-18T00:00:00.000Z", "2026-12-18T00:00:00.000Z",
                       "2026-12-15T00:00:00.000Z", "2026-12-16T00:00:00.000Z"});
      DecisionRecord d;
      d.event_id = id;
      d.decision_json = json;
      d.verdict = "yellow";
      d.pc = 1e-5;
      d.method = "foster";
      d.computed_at = "2026-12-16T00:00:00.000Z";
      for (int k = 0; k < cdms_per_decision; ++k)
        d.cdm_hashes.push_back(rows[e * cdms_per_decision + k].content_hash);
      benchmark::DoNotOptimize(s->commit_event_decision(
          d, {{id, "brief", "out/events/" + id + "/brief.pdf", rows[e].content_hash}}));
    }
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.SetLabel(backend_name(backend));
  state.counters["decisions_per_s"] =
      benchmark::Counter(decisions, benchmark::Counter::kIsIterationInvariantRate);
  seconds()[std::string("2000 decisions, ") + backend_name(backend)] =
      total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CommitDecisions)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The listing a rerun and a summary read (events_with_latest_verdict) over 500 decisions of
// a real decision's size (1.2 MB of JSON each). Schema 3 kept the JSON in the decisions row, and
// SQLite reaches a column stored after it only through its overflow pages (600 MB read per
// listing); schema 4 keeps it in decision_documents.
void BM_ListDecidedEvents(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  constexpr int events = 500;
  auto s = fresh_store(backend);
  if (!s) {
    state.SkipWithError("PostgreSQL could not start");
    return;
  }
  const auto rows = cdm_batch(events, "L");
  for (int e = 0; e < events; ++e)
    s->upsert_event({"L" + std::to_string(e), "12345", std::to_string(e),
                     "2026-12-18T00:00:00.000Z", "2026-12-18T00:00:00.000Z",
                     "2026-12-18T00:00:00.000Z", "2026-12-15T00:00:00.000Z",
                     "2026-12-16T00:00:00.000Z"});
  std::vector<CdmRecord> linked = rows;
  for (int e = 0; e < events; ++e) linked[e].event_id = "L" + std::to_string(e);
  s->record_cdms(linked);
  const std::string json(1200000, 'j');  // a decision's JSON with its Pc grids [bytes]
  for (int e = 0; e < events; ++e) {
    DecisionRecord d;
    d.event_id = "L" + std::to_string(e);
    d.decision_json = json;
    d.verdict = "yellow";
    d.pc = 1e-5;
    d.method = "foster";
    d.computed_at = "2026-12-16T00:00:00.000Z";
    d.summary_row = std::string(400, 'r');
    d.cdm_hashes = {rows[e].content_hash};
    s->commit_event_decision(d, {});
  }
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s->events_with_latest_verdict());
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.SetLabel(backend_name(backend));
  seconds()[std::string("listing of 500 decided events, ") + backend_name(backend)] =
      total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ListDecidedEvents)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& s = seconds();
  const auto base = s.find("10000 CDMs, sqlite, one transaction");
  std::printf(
      "\nstore figures (mean wall time of a run; ratio to SQLite's 10,000 CDMs in one "
      "transaction, same process):\n");
  for (const auto& [what, t] : s)
    std::printf("  %-48s %9.3f s  x%.2f\n", what.c_str(), t,
                base == s.end() ? 0.0 : t / base->second);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec))
    if (e.path().filename().string().rfind("apsis-store-bench-", 0) == 0)
      fs::remove_all(e.path(), ec);
  return 0;
}
