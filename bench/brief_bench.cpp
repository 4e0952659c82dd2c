// bench/brief_bench.cpp: the cost of one default briefing (the unit of a nightly job), per
// bundled event, split in its stages: decide (the fast Pc methods, the escalation the usage
// checks ask for, the 81 x 81 Kp-Ks map, the curves, realism and trend), the orbits render, and
// the whole brief (decide + every figure + the PDF, both 3-D views with one GL context), on each
// GL backend. Goal (issue 11): every bundled event's default briefing under 1 s wall on the
// 2-core machine. Also (issue 13): a 1600 x 1000 4x-MSAA encounter frame on llvmpipe against the
// fill rate measured in the same process (full-frame quads into the same framebuffer).
// Run: build/bench/apsis_bench_brief [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/decision/decision.h"
#include "render/context/framebuffer.h"
#include "render/context/gl_context.h"
#include "render/scene/background.h"
#include "render/scene/flat_batch.h"
#include "render/views/encounter_view.h"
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

render::GlBackend backend(const benchmark::State& state) {
  return render::compiled_gl_backends().at(static_cast<size_t>(state.range(1)));
}

void BM_RenderOrbits(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name + " " + render::gl_backend_name(backend(state)));
  render::ViewOptions vo;
  vo.width = vo.height = report::BriefOptions{}.render_width;
  const auto ctx = render::create_offscreen_context(backend(state));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        render::render_orbits_view(*ctx, render::orbits_input(e.conjunction), vo));
  }
}

void BM_RenderEncounter(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name + " " + render::gl_backend_name(backend(state)));
  const auto ctx = render::create_offscreen_context(backend(state));
  render::ViewOptions vo{report::BriefOptions{}.encounter_width,
                         report::BriefOptions{}.encounter_height};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        render::render_encounter_view(*ctx, render::encounter_input(e.conjunction), vo));
  }
}

// A briefing as the nightly job makes them: on a thread that has briefed before, so the GL
// context, the compiled programs, the Earth maps and the models are kept (one warm-up brief
// outside the timing).
void BM_Brief(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name + " " + render::gl_backend_name(backend(state)));
  report::BriefOptions bo;
  bo.gl = backend(state);
  benchmark::DoNotOptimize(report::make_brief(compute::decide(e.conjunction, options(e)), bo));
  for (auto _ : state) {
    benchmark::DoNotOptimize(report::make_brief(compute::decide(e.conjunction, options(e)), bo));
  }
}

// The same briefing as the first of its thread (what `apsis brief` does once a process): each
// iteration on a new thread, so the context is made, the shaders compiled and the Earth maps
// and models loaded again. The difference to BM_Brief is the per-thread setup the nightly saves.
void BM_BriefFirstInThread(benchmark::State& state) {
  const Event& e = events()[state.range(0)];
  state.SetLabel(e.name + " " + render::gl_backend_name(backend(state)));
  report::BriefOptions bo;
  bo.gl = backend(state);
  for (auto _ : state) {
    std::thread t([&] {
      benchmark::DoNotOptimize(report::make_brief(compute::decide(e.conjunction, options(e)), bo));
    });
    t.join();
  }
}

// The encounter view of the default event at 1600 x 1000 with 4x MSAA, on a kept context (the
// models and meshes cached), and the fill rate of the same framebuffer: 20 full-frame quads a
// run (the background gradient's), glFinish'ed. Counters: one fill's time, samples a second.
void BM_Frame1600x1000(benchmark::State& state) {
  const auto ctx = render::create_offscreen_context(backend(state));
  state.SetLabel(render::gl_backend_name(backend(state)));
  const render::ViewOptions vo{1600, 1000};
  const auto in = render::encounter_input(events()[0].conjunction);
  render::render_encounter_view(*ctx, in, vo);  // warm: shaders compiled, models loaded
  double fill_s = 0;
  {
    render::Framebuffer fb(1600, 1000, 4);
    fb.bind();
    const render::ShaderProgram& flat = render::flat_program(*ctx);
    render::draw_background_gradient(flat);
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kFills = 20;
    for (int k = 0; k < kFills; ++k) render::draw_background_gradient(flat);
    glFinish();
    fill_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kFills;
  }
  for (auto _ : state) benchmark::DoNotOptimize(render::render_encounter_view(*ctx, in, vo));
  state.counters["fill_ms"] = 1e3 * fill_s;
  state.counters["samples_per_s"] = 1600.0 * 1000 * 4 / fill_s;
}

void all_events(benchmark::internal::Benchmark* b) {
  for (size_t k = 0; k < render::compiled_gl_backends().size(); ++k) {
    for (size_t i = 0; i < events().size(); ++i)
      b->Args({static_cast<int>(i), static_cast<int>(k)});
  }
}

void events_only(benchmark::internal::Benchmark* b) {
  for (size_t i = 0; i < events().size(); ++i) b->Arg(static_cast<int>(i));
}

void all_backends(benchmark::internal::Benchmark* b) {
  for (size_t k = 0; k < render::compiled_gl_backends().size(); ++k)
    b->Args({0, static_cast<int>(k)});
}

}  // namespace

BENCHMARK(BM_Decide)->Apply(events_only)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RenderOrbits)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RenderEncounter)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Brief)->Apply(all_events)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_BriefFirstInThread)
    ->Apply(all_backends)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK(BM_Frame1600x1000)->Apply(all_backends)->Unit(benchmark::kMillisecond)->Iterations(5);

BENCHMARK_MAIN();
