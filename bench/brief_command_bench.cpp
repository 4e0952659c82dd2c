// bench/brief_command_bench.cpp: `apsis brief EVENT -o OUT.pdf` as a user runs it, a new process
// each time (process start, 59 shared libraries, the GL context, the shader JIT, the Earth maps,
// deciding, every figure, the PDF), on every bundled event: the default event, the 16 CASI
// events and the LEO series with --history. Goal (issue 11): each under 1 s wall on the 2-core
// machine; the summary after the table gives the median and the worst over the events.
// Two cases: `first` gives each run a fresh XDG_CACHE_HOME (no Mesa shader cache, as on the first
// run on a machine); `warm` keeps one (every later run). The environment is otherwise the
// caller's: run it without MESA_SHADER_CACHE_DISABLE or LP_NUM_THREADS to measure what a user
// gets. Wall time (UseRealTime): the command's two render lanes and llvmpipe's threads run
// beside the main thread.
// Run: build/bench/apsis_bench_brief_command [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace {

struct Event {
  std::string name;
  std::vector<std::string> args;  // after `apsis brief`
};

std::vector<Event> bundled_events() {
  const fs::path data = fs::path(APSIS_SOURCE_DIR) / "data/events";
  std::vector<Event> v{{"default", {(data / "default.cdm").string()}}};
  for (const char* regime : {"leo", "meo", "geo", "heo"}) {
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(data / "casi" / regime)) {
      if (f.path().extension() == ".cdm") files.push_back(f.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) v.push_back({f.stem().string(), {f.string()}});
  }
  const fs::path series = data / "casi/series-leo/leo000000";
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(series)) files.push_back(f.path());
  std::sort(files.begin(), files.end());
  v.push_back({"series-leo-with-history", {files.back().string(), "--history", series.string()}});
  return v;
}

// Runs apsis with `args` and XDG_CACHE_HOME=cache; throws when it does not exit 0.
void run_apsis(const std::vector<std::string>& args, const fs::path& cache) {
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) {
    if (std::string(*e).rfind("XDG_CACHE_HOME=", 0) != 0) env_text.push_back(*e);
  }
  env_text.push_back("XDG_CACHE_HOME=" + cache.string());
  std::vector<char*> envp, argv;
  for (auto& s : env_text) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> all{APSIS_CLI};
  all.insert(all.end(), args.begin(), args.end());
  for (auto& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);  // the methods' warnings
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, APSIS_CLI, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " APSIS_CLI);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("apsis brief failed on " + args.front());
  }
}

fs::path scratch() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("apsis-brief-command-bench-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::map<std::string, std::vector<double>>& wall_by_case() {
  static std::map<std::string, std::vector<double>> w;
  return w;
}

void BM_BriefCommand(benchmark::State& state, const Event& e, bool first_run) {
  std::vector<std::string> args{"brief"};
  args.insert(args.end(), e.args.begin(), e.args.end());
  args.push_back("-o");
  args.push_back((scratch() / (e.name + ".pdf")).string());
  const fs::path warm = scratch() / "warm-cache";
  if (!first_run) run_apsis(args, warm);  // fills the kept cache for this event's shaders
  for (auto _ : state) {
    const fs::path cache = first_run ? scratch() / "first-run-cache" : warm;
    if (first_run) fs::remove_all(cache);
    const auto t0 = std::chrono::steady_clock::now();
    run_apsis(args, cache);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(s);
    wall_by_case()[first_run ? "first" : "warm"].push_back(s);
  }
  state.SetLabel(e.name);
}

}  // namespace

int main(int argc, char** argv) {
  static const std::vector<Event> events = bundled_events();
  for (const bool first : {true, false}) {
    for (const Event& e : events) {
      benchmark::RegisterBenchmark(
          ("BM_BriefCommand/" + std::string(first ? "first/" : "warm/") + e.name).c_str(),
          [&e, first](benchmark::State& s) { BM_BriefCommand(s, e, first); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // Median and worst over every run of each case (each event's runs included).
  for (auto& [name, w] : wall_by_case()) {
    std::sort(w.begin(), w.end());
    const size_t n = w.size();
    const double median = n % 2 ? w[n / 2] : 0.5 * (w[n / 2 - 1] + w[n / 2]);
    std::printf("%s run: %zu briefs, median %.3f s, worst %.3f s wall\n", name.c_str(), n, median,
                w.back());
  }
  fs::remove_all(scratch());
  return 0;
}
