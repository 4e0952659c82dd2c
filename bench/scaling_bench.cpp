// bench/scaling_bench.cpp: cost of the Kp-Ks map. The requirement: a 256 x 256 map (Pc and the
// D1/D2 flags at every node) under 50 ms on one core. The baseline in the same process is 65536
// plain pc_foster calls on the same nodes' planes (Pc only), so the ratio map / baseline is the
// price of the derivatives. Two encounters: the spec's case A (isotropic) and the bundled default
// event (data/events/default.cdm, anisotropic, real geometry); then the whole product (grid,
// one-factor maxima, CARA D3, box summary, ridges) at 81 x 81 and 256 x 256.
// Run: build/bench/apsis_bench_scaling [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/pc/foster.h"
#include "compute/scaling/kp_ks_map.h"

using namespace apsis::compute;

namespace {

ScaledEncounter case_a() {
  return make_scaled_encounter(Vector2d(300, 0), 1e4 * Matrix2d::Identity(),
                               4e4 * Matrix2d::Identity(), 10.0);
}

ScaledEncounter default_event() {
  static const ScaledEncounter e = [] {
    CdmReadOptions ro;
    ro.lenient_units = true;
    const Cdm cdm = read_cdm_file(
        (std::filesystem::path(APSIS_SOURCE_DIR) / "data/events/default.cdm").string(), ro);
    ConjunctionOptions co;
    if (!cdm.hbr_comment_m) co.hbr_m = 10.0;
    return make_scaled_encounter(conjunction_from_cdm(cdm, co));
  }();
  return e;
}

ScaledEncounter pick(int which) { return which == 0 ? case_a() : default_event(); }

void BM_MapGrid(benchmark::State& state) {
  const ScaledEncounter e = pick(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(state.range(1));
  KpKsMap m;
  m.kp = scale_axis_values({0.1, 10, n, AxisSpacing::log});
  m.ks = m.kp;
  for (auto _ : state) {
    fill_kp_ks_grid(e, m);
    benchmark::DoNotOptimize(m.pc.data());
  }
  state.counters["adaptive_nodes"] = m.adaptive_nodes;
  state.counters["ns_per_node"] =
      benchmark::Counter(static_cast<double>(n) * n, benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void BM_FosterBaseline(benchmark::State& state) {
  const ScaledEncounter e = pick(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(state.range(1));
  const std::vector<double> k = scale_axis_values({0.1, 10, n, AxisSpacing::log});
  for (auto _ : state) {
    double sum = 0;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) sum += pc_foster(scaled_plane(e, k[c], k[r]), e.hbr).pc;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns_per_node"] =
      benchmark::Counter(static_cast<double>(n) * n, benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void BM_MapFull(benchmark::State& state) {
  const ScaledEncounter e = pick(static_cast<int>(state.range(0)));
  KpKsMapOptions o;
  o.kp.n = o.ks.n = static_cast<int>(state.range(1));
  o.box = RealisticBox{0.5, 2, 0.5, 2};
  for (auto _ : state) {
    const KpKsMap m = kp_ks_map(e, o);
    benchmark::DoNotOptimize(m.pc.data());
  }
}

}  // namespace

// Arguments: (encounter: 0 case A, 1 default event; grid side).
BENCHMARK(BM_MapGrid)->Args({0, 256})->Args({1, 256})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FosterBaseline)->Args({0, 256})->Args({1, 256})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MapFull)
    ->Args({0, 81})
    ->Args({1, 81})
    ->Args({0, 256})
    ->Args({1, 256})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
