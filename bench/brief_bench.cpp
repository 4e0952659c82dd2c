// bench/brief_bench.cpp: the cost of one default briefing (the unit of a nightly job), per
// bundled event, split in its stages: decide (the fast Pc methods, the escalation the usage
// checks ask for, the 81 x 81 Kp-Ks map, the curves, realism and trend), the orbits render, and
// the whole brief (decide + every figure + the PDF). Goal (issue 11): every bundled event's
// default briefing under 1 s wall on the 2-core machine.
// Run: build/bench/apsis_bench_brief [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/decision/decision.h"
#include "render/views/orbits_view.h"
#include "report/brief/brief.h"

using namespace apsis;
namespace fs = std::filesystem;

namespace {

struct Event {
  std::string name;
  compute::Conjunction conjunction;
  std::vector<compute::Conjunction> history;
};

compute::Conjunction load(const fs::path& p) {
  return compute::conjunction_from_cdm(compute::read_cdm_file(p.string()));
}

const std::vector<Event>& events() {
  static const std::vector<Event> all = [] {
    std::vector<Event> v;
    const fs::path data = fs::path(APSIS_SOURCE_DIR) / "data/events";
    v.push_back({"default", load(data / "default.cdm"), {}});
    for (const char* regime : {"leo", "meo", "geo", "heo"}) {
      std::vector<fs::path> files;
      for (const auto& f : fs::directory_iterator(data / "casi" / regime)) {
        if (f.path().extension() == ".cdm") files.push_back(f.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) v.push_back({f.stem().string(), load(f), {}});
    }
    const fs::path series = data / "casi/series-leo/leo000000";
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(series)) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    Event e{"series-leo-with-history", load(files.back()), {}};
    for (const auto& f : files) e.history.push_back(load(f));
    v.push_back(std::move(e));
    return v;
  }();
  return all;
}

compute::DecisionOptions options(const Event& e) {
  compute::DecisionOptions o;
  o.assess.methods = {"fast"};
  o.history = e.history;
  return o;
}

void BM_Decide(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name);
  for (auto _ : state) benchmark::DoNotOptimize(compute::decide(e.conjunction, options(e)));
}

void BM_RenderOrbits(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name);
  render::ViewOptions vo;
  vo.width = vo.height = report::BriefOptions{}.render_width;
  for (auto _ : state) {
    benchmark::DoNotOptimize(render::render_orbits_view(render::orbits_input(e.conjunction), vo));
  }
}

void BM_Brief(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name);
  for (auto _ : state) {
    benchmark::DoNotOptimize(report::make_brief(compute::decide(e.conjunction, options(e))));
  }
}

void all_events(benchmark::internal::Benchmark* b) {
  for (size_t i = 0; i < events().size(); ++i) b->Arg(static_cast<int>(i));
}

}  // namespace

BENCHMARK(BM_Decide)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RenderOrbits)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Brief)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
