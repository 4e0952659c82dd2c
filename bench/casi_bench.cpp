// CASI speed: drawing, building (exact TCA, the CDM's own foster Pc) and writing events as KVN
// text, per event, with reading the same text back as the baseline in the same process.
// `apsis casi --count 10000` adds the file system on top (see the README).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "compute/casi/casi.h"
#include "compute/casi/series.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/ccsds/cdm_writer.h"

namespace {
using namespace apsis::compute;

void BM_CasiEventToKvn(benchmark::State& state) {
  const Regime regime = static_cast<Regime>(state.range(0));
  uint64_t i = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string kvn = cdm_to_kvn(make_casi_cdm(draw_event_spec(regime, 7, i++)));
    bytes += kvn.size();
    benchmark::DoNotOptimize(kvn.data());
  }
  state.SetLabel(regime_name(regime));
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_CasiEventToKvn)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_CasiEventToXml(benchmark::State& state) {
  uint64_t i = 0;
  for (auto _ : state) {
    const std::string xml = cdm_to_xml(make_casi_cdm(draw_event_spec(Regime::leo, 7, i++)));
    benchmark::DoNotOptimize(xml.data());
  }
}
BENCHMARK(BM_CasiEventToXml)->Unit(benchmark::kMicrosecond);

// Baseline: reading one event's KVN text.
void BM_ReadKvnBaseline(benchmark::State& state) {
  std::vector<std::string> texts;
  for (uint64_t i = 0; i < 256; ++i)
    texts.push_back(cdm_to_kvn(make_casi_cdm(draw_event_spec(Regime::leo, 7, i))));
  size_t i = 0;
  for (auto _ : state) {
    const Cdm c = parse_cdm(texts[i++ % texts.size()], "bench");
    benchmark::DoNotOptimize(c.miss_distance);
  }
}
BENCHMARK(BM_ReadKvnBaseline)->Unit(benchmark::kMicrosecond);

void BM_CasiSeries19(benchmark::State& state) {
  const CasiEventSpec e = draw_event_spec(Regime::leo, 7, 0);
  SeriesSpec s;
  for (auto _ : state) {
    s.seed++;
    const std::vector<Cdm> series = make_cdm_series(e, s);
    benchmark::DoNotOptimize(series.data());
  }
}
BENCHMARK(BM_CasiSeries19)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
