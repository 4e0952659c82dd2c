// bench/hall3d_bench.cpp: the hall3d method (3-D Nc, compute/pc/hall3d.h) on every bundled event
// (data/events/**/*.cdm, read as the CLI reads them), one benchmark an event, CPU time (the
// machine is shared: wall time counts the other processes' turns on the cores).
// Run: build/bench/apsis_bench_hall3d [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_method.h"

using namespace apsis::compute;
namespace fs = std::filesystem;

namespace {

struct Event {
  std::string name;  // path under data/events
  PcInput input;
};

std::vector<Event> bundled_events() {
  const fs::path root = fs::path(APSIS_SOURCE_DIR) / "data/events";
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && e.path().extension() == ".cdm") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Event> out;
  for (const fs::path& f : files) {
    const Conjunction c = conjunction_from_cdm(read_cdm_file(f.string()));
    out.push_back({fs::relative(f, root).string(), pc_input(c, make_encounter(c))});
  }
  return out;
}

void hall3d_event(benchmark::State& state, const PcMethod* m, const PcInput* in) {
  for (auto _ : state) benchmark::DoNotOptimize(m->compute(*in).pc);
}

}  // namespace

int main(int argc, char** argv) {
  static const std::vector<Event> events = bundled_events();
  const PcMethod* m = find_pc_method("hall3d");
  for (const Event& e : events) {
    benchmark::RegisterBenchmark(("hall3d/" + e.name).c_str(), hall3d_event, m, &e.input)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
