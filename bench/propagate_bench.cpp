// bench/propagate_bench.cpp: speed of compute/propagate/numerical. burn_points for a trade
// space (LEO 700 km, J2, 200 lead times over 5 orbits, one backward sweep), against baselines
// in the same process: one propagate_with_stm over the 5 orbits (the sweep's floor) and 200
// separate propagate_with_stm calls (what the sweep replaces).
// Measured 2026-12-17 (2 shared cores, load ~9, CPU time, median of 3): burn_points J2 0.85 ms,
// 1.2 x one propagate_with_stm over the 5 orbits (0.70 ms), 86 x faster than 200 separate
// propagate_with_stm calls (73 ms); two-body 0.79 ms; cw 0.39 ms.
// Run: build/bench/apsis_bench_propagate [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <vector>

#include "compute/propagate/kepler_elements.h"
#include "compute/propagate/numerical.h"

namespace apsis::compute {
namespace {

const CartesianState kLeo = cartesian_from_elements(
    KeplerElements{kEarthRadius + 700e3, 0.001, 98.2 * kPi / 180, 0.4, 0.5, 0.3});

std::vector<double> leads(int count, double orbits) {
  const double period = orbital_period(kLeo);
  std::vector<double> out;
  for (int i = 1; i <= count; ++i) out.push_back(orbits * period * i / count);
  return out;
}

DynamicsModel model_of(const benchmark::State& state) {
  return state.range(0) == 0 ? DynamicsModel::two_body : DynamicsModel::j2;
}

void BM_BurnPoints200Leads5Orbits(benchmark::State& state) {
  const std::vector<double> l = leads(200, 5);
  PropagationOptions o;
  o.model = model_of(state);
  for (auto _ : state) benchmark::DoNotOptimize(burn_points(kLeo, l, o));
}
BENCHMARK(BM_BurnPoints200Leads5Orbits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PropagateWithStm5Orbits(benchmark::State& state) {
  PropagationOptions o;
  o.model = model_of(state);
  const double dt = -5 * orbital_period(kLeo);
  for (auto _ : state) benchmark::DoNotOptimize(propagate_with_stm(kLeo, dt, o));
}
BENCHMARK(BM_PropagateWithStm5Orbits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Propagate5Orbits(benchmark::State& state) {
  PropagationOptions o;
  o.model = model_of(state);
  const double dt = -5 * orbital_period(kLeo);
  for (auto _ : state) benchmark::DoNotOptimize(propagate(kLeo, dt, o));
}
BENCHMARK(BM_Propagate5Orbits)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_SeparatePropagations200Leads5Orbits(benchmark::State& state) {
  const std::vector<double> l = leads(200, 5);
  PropagationOptions o;
  o.model = model_of(state);
  for (auto _ : state)
    for (double lead : l) benchmark::DoNotOptimize(propagate_with_stm(kLeo, -lead, o));
}
BENCHMARK(BM_SeparatePropagations200Leads5Orbits)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BurnPointsCw200Leads(benchmark::State& state) {
  const std::vector<double> l = leads(200, 5);
  PropagationOptions o;
  o.model = DynamicsModel::cw;
  for (auto _ : state) benchmark::DoNotOptimize(burn_points(kLeo, l, o));
}
BENCHMARK(BM_BurnPointsCw200Leads)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace apsis::compute

BENCHMARK_MAIN();
