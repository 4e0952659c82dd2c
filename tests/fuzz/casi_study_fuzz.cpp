// Fuzz target: a CASI study file (compute/casi/study.cpp on toml++), then the first event it
// draws, its CDM, and its series when the study has one (what `apsis casi` does per event).
// A series of more than 1,000 CDMs (the bound is 10,000) is counted and refused or accepted as
// `apsis casi` would, but not made: each CDM repeats the same work, about 0.9 ms of CPU under
// ASan (a 6,763-CDM series took 6 s, near libFuzzer's -timeout=10 of scripts/fuzz).
#include "compute/casi/series.h"
#include "compute/casi/study.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apsis::compute;
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const CasiStudy s = parse_casi_study(apsis::fuzz::as_text(data, size), "fuzz.toml");
    const CasiEventSpec e = draw_study_event(s, 0);
    (void)make_casi_cdm(e, s.lead_days * 86400.0);
    if (!s.series) return;
    const SeriesSpec spec = study_series_spec(s, 0);
    if (series_cdm_count(spec) <= 1000) (void)make_cdm_series(e, spec);
  });
}
