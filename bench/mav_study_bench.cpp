// The whole MAV study's speed (issue 6: under 60 s on this 2-core machine): the 10,000-run LHS
// with its analysis (percentiles and bootstrap bands, filtering, tree, trend fits, the 1219-term
// PCE), and the N = 315 pick-freeze design (9,450 runs) with its bootstrap, each timed once
// (real time, both cores), beside the model alone on the same rows as the baseline.
#include <benchmark/benchmark.h>

#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "compute/uq/analysis.h"
#include "compute/uq/design.h"

namespace {
using namespace apsis::compute;

void BM_MavLhsRunsOnly(benchmark::State& state) {
  const MavStudy s = default_mav_study();
  const UqModel m = mav_uq_model(s.model);
  for (auto _ : state) {
    const SampleTable t = run_lhs_sample(m, s.inputs, 10000, s.seed, false);
    benchmark::DoNotOptimize(t.y.data());
  }
}
BENCHMARK(BM_MavLhsRunsOnly)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_MavLhsStudy(benchmark::State& state) {
  const MavStudy s = default_mav_study();
  const UqModel m = mav_uq_model(s.model);
  for (auto _ : state) {
    const SampleTable t = run_lhs_sample(m, s.inputs, 10000, s.seed, false);
    const UqAnalysis a = analyse_sample(m, s.inputs, t, s.analysis);
    benchmark::DoNotOptimize(&a);
  }
}
BENCHMARK(BM_MavLhsStudy)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_MavSobolStudy(benchmark::State& state) {
  const MavStudy s = default_mav_study();
  const UqModel m = mav_uq_model(s.model);
  for (auto _ : state) {
    const SobolSample ss = run_sobol_sample(m, s.inputs, 315, s.seed);
    const auto idx = sobol_study_indices(ss, s.analysis.bootstrap, s.seed);
    benchmark::DoNotOptimize(idx.data());
  }
}
BENCHMARK(BM_MavSobolStudy)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The analysis steps alone on one sample, to see where the time goes.
void BM_MavAnalysisOnly(benchmark::State& state) {
  const MavStudy s = default_mav_study();
  const UqModel m = mav_uq_model(s.model);
  const SampleTable t = run_lhs_sample(m, s.inputs, 10000, s.seed, false);
  UqAnalysisSettings st = s.analysis;
  st.pce = state.range(0) != 0;
  for (auto _ : state) {
    const UqAnalysis a = analyse_sample(m, s.inputs, t, st);
    benchmark::DoNotOptimize(&a);
  }
  state.SetLabel(st.pce ? "with PCE (1219 terms)" : "without PCE");
}
BENCHMARK(BM_MavAnalysisOnly)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
