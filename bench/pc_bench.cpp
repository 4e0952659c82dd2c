// bench/pc_bench.cpp: time of one Foster Pc evaluation over encounters made from the bundled
// event with scaled covariances and radii (1e-300 < Pc < 1), and of reading one CDM.
// Run: build/bench/apsis_bench_pc
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/foster.h"

using namespace apsis::compute;

namespace {

std::vector<std::pair<EncounterPlane, double>> encounters() {
  const Conjunction c = conjunction_from_cdm(
      read_cdm_file(std::string(APSIS_SOURCE_DIR) + "/data/events/default.cdm"));
  const Encounter e = make_encounter(c);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> logk(-1.0, 1.0), logr(-0.5, 1.5), angle(0, 6.2831853);
  std::vector<std::pair<EncounterPlane, double>> out;
  for (int i = 0; i < 1000; ++i) {
    EncounterPlane p = e.plane;
    const double k = std::pow(10.0, logk(rng));
    p.cov *= k * k;
    const double a = angle(rng);
    p.miss = Eigen::Rotation2Dd(a) * p.miss * std::pow(10.0, logk(rng));
    out.emplace_back(p, std::pow(10.0, logr(rng)));
  }
  return out;
}

void BM_Foster(benchmark::State& state) {
  const auto cases = encounters();
  size_t i = 0;
  for (auto _ : state) {
    const auto& [plane, hbr] = cases[i++ % cases.size()];
    benchmark::DoNotOptimize(pc_foster(plane, hbr).pc);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Foster);

void BM_ReadCdm(benchmark::State& state) {
  const std::string path = std::string(APSIS_SOURCE_DIR) + "/data/events/default.cdm";
  for (auto _ : state) benchmark::DoNotOptimize(read_cdm_file(path).tca.seconds);
}
BENCHMARK(BM_ReadCdm);

}  // namespace

BENCHMARK_MAIN();
