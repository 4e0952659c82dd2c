// Fuzz target: a CASI study file (compute/casi/study.cpp on toml++), then the first event it
// draws, its CDM, and its series when the study has one (what `apsis casi` does per event).
#include "compute/casi/study.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apsis::compute;
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const CasiStudy s = parse_casi_study(apsis::fuzz::as_text(data, size), "fuzz.toml");
    const CasiEventSpec e = draw_study_event(s, 0);
    (void)make_casi_cdm(e, s.lead_days * 86400.0);
    if (s.series) (void)make_cdm_series(e, study_series_spec(s, 0));
  });
}
