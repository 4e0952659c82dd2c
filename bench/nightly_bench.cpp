// bench/nightly_bench.cpp: throughput of the nightly job (`apsis nightly`): events decided and
// briefed per hour on this machine, with the SQLite store and with PostgreSQL (a throwaway
// cluster, tests/support/postgres_server.h), against a baseline run in the same process: the
// same events done one process per step (`apsis decide LATEST --history ... -o d.json`, then
// `apsis brief --decision d.json` for yellow and red events), the loop a shell script would
// run before the nightly job existed. Also the rerun with nothing new (goal: under 2 s for
// 2,000 events). And a Python peer doing the same per event (bench/python_nightly_peer.py: read
// the KVN CDMs, scipy's dblquad for Foster's Pc, two matplotlib figures, a PdfPages PDF for
// yellow and red events), run last on the same inbox with the same J processes at once: its
// counter python_over_apsis_sqlite is the peer's wall time over Nightly/sqlite's. Each benchmark
// is one run of a whole inbox (Iterations(1), wall time).
// Run: build/bench/apsis_bench_nightly [--events N] [--jobs J] [--benchmark_filter=...]
//   --events N: CASI LEO series events in the inbox (default 40; 4 CDMs each)
// The peer needs Debian's python3-scipy and python3-matplotlib (apt-get install
// python3-matplotlib); without them it is reported as skipped, and nothing is installed here.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/postgres_server.h"
#include "tests/support/run.h"

namespace fs = std::filesystem;
using apsis::test::quote;
using apsis::test::run;

namespace {

int g_events = 40, g_jobs = 2;
double g_nightly_sqlite_s = 0;  // Nightly/sqlite's wall time, for the peer's ratio [s]
const std::string kApsis = APSIS_CLI;
const std::string kEnv = "SOURCE_DATE_EPOCH=1797206400 ";

fs::path work() {
  static const fs::path p =
      fs::temp_directory_path() / ("apsis-nightly-bench-" + std::to_string(getpid()));
  return p;
}

const fs::path& inbox() {
  static const fs::path d = [] {
    const fs::path in = work() / "inbox";
    fs::remove_all(in);
    const auto r =
        run(kApsis + " casi --regime leo --series --count " + std::to_string(g_events) +
            " --seed 7 --first-lead 3 --last-lead 1.5 --step-hours 12 -o " + quote(in.string()));
    if (r.code != 0) std::fprintf(stderr, "casi failed: %s\n", r.out.c_str());
    return in;
  }();
  return d;
}

double seconds_of(const std::string& cmd, apsis::test::RunResult* out = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run(cmd);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.code != 0)
    std::fprintf(stderr, "failed (%d): %s\n%s\n", r.code, cmd.c_str(), r.out.c_str());
  if (out) *out = r;
  return s;
}

void report(benchmark::State& state, double seconds, int events, int briefs) {
  state.SetIterationTime(seconds);
  state.counters["events"] = events;
  state.counters["briefs"] = briefs;
  state.counters["events_per_hour"] = events / seconds * 3600;
}

int briefs_in(const fs::path& out) {
  int n = 0;
  for (const auto& f : fs::recursive_directory_iterator(out))
    n += f.path().filename() == "brief.pdf";
  return n;
}

void nightly(benchmark::State& state, const std::string& db_kind) {
  std::string db;
  const fs::path out = work() / ("out-" + db_kind);
  fs::remove_all(out);
  if (db_kind == "postgresql") {
    auto* server = apsis::test::PostgresServer::instance();
    if (!server) {
      state.SkipWithError(("no PostgreSQL: " + apsis::test::PostgresServer::why_not()).c_str());
      return;
    }
    static int n = 0;
    const std::string schema = "bench" + std::to_string(++n);
    server->psql("CREATE SCHEMA " + schema);
    db = server->url(schema);
  } else {
    db = "sqlite:" + (out / "nightly.db").string();
  }
  const std::string cmd = kEnv + kApsis + " nightly " + quote(inbox().string()) + " -o " +
                          quote(out.string()) + " --db " + quote(db) + " --no-progress --jobs " +
                          std::to_string(g_jobs);
  for (auto _ : state) {
    const double s = seconds_of(cmd);
    if (db_kind == "sqlite") g_nightly_sqlite_s = s;
    report(state, s, g_events, briefs_in(out));
    // The rerun with nothing new: nothing decided, the summary written again.
    state.counters["rerun_s"] = seconds_of(cmd);
  }
}

// The baseline: one process a step, the events' CDMs as `casi --series` laid them out.
void process_per_event(benchmark::State& state) {
  const fs::path out = work() / "out-processes";
  for (auto _ : state) {
    fs::remove_all(out);
    fs::create_directories(out);
    std::string script = "set -e; cd " + quote(out.string()) + "; ";
    // J events at once, as the nightly's --jobs: xargs -P.
    script += "ls -d " + quote(inbox().string()) + "/*/ | xargs -P " + std::to_string(g_jobs) +
              " -I{} sh -c 'd={}; id=$(basename $d); last=$(ls $d*.cdm | tail -1); " + kEnv +
              kApsis + " decide $last --history $d -o $id.json >/dev/null; " +
              "if ! grep -q \"\\\"level\\\": \\\"green\\\"\" $id.json; then " + kEnv + kApsis +
              " brief --decision $id.json -o $id.pdf >/dev/null; fi'";
    const double s = seconds_of("sh -c " + quote(script));
    int pdfs = 0;
    for (const auto& f : fs::directory_iterator(out)) pdfs += f.path().extension() == ".pdf";
    report(state, s, g_events, pdfs);
  }
}

// The Python peer: the inbox split into J parts by event folder, one python3 process each (as
// the nightly's --jobs J threads), so both use the same cores.
void python_peer(benchmark::State& state) {
  const fs::path script = fs::path(APSIS_SOURCE_DIR) / "bench/python_nightly_peer.py";
  if (run("/usr/bin/python3 -c 'import scipy, matplotlib'").code != 0) {
    state.SkipWithError(
        "the Python peer needs python3-scipy and python3-matplotlib (apt-get install "
        "python3-matplotlib)");
    return;
  }
  const fs::path out = work() / "out-python";
  for (auto _ : state) {
    fs::remove_all(out);
    std::vector<fs::path> events;
    for (const auto& f : fs::directory_iterator(inbox()))
      if (f.is_directory()) events.push_back(f.path());
    std::sort(events.begin(), events.end());
    std::string script_text = "set -e; ";
    for (int j = 0; j < g_jobs; ++j) {
      const fs::path part = work() / ("python-inbox-" + std::to_string(j));
      fs::remove_all(part);
      fs::create_directories(part);
      for (size_t i = j; i < events.size(); i += g_jobs)
        fs::create_directory_symlink(events[i], part / events[i].filename());
      script_text += "/usr/bin/python3 " + quote(script.string()) + " " + quote(part.string()) +
                     " " + quote((out / std::to_string(j)).string()) + " > /dev/null & ";
    }
    script_text += "wait";
    const double s = seconds_of("sh -c " + quote(script_text));
    int pdfs = 0;
    for (const auto& f : fs::recursive_directory_iterator(out))
      pdfs += f.path().extension() == ".pdf";
    report(state, s, g_events, pdfs);
    if (g_nightly_sqlite_s > 0) state.counters["python_over_apsis_sqlite"] = s / g_nightly_sqlite_s;
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--events" && i + 1 < argc) g_events = std::atoi(argv[++i]);
    if (a == "--jobs" && i + 1 < argc) g_jobs = std::atoi(argv[++i]);
  }
  setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::RegisterBenchmark("ProcessPerEvent_baseline", process_per_event)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kSecond);
  benchmark::RegisterBenchmark("Nightly/sqlite", nightly, std::string("sqlite"))
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kSecond);
  benchmark::RegisterBenchmark("Nightly/postgresql", nightly, std::string("postgresql"))
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kSecond);
  benchmark::RegisterBenchmark("PythonPeer/scipy_matplotlib", python_peer)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kSecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(work());
  return 0;
}
