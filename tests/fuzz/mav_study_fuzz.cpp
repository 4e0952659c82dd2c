// Fuzz target: a MAV study file (compute/mav/study.cpp on toml++): its inputs, predicates,
// requirements and model options, and the UQ model built from them (`apsis mav inputs`).
#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apsis::compute;
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const MavStudy s = parse_mav_study(apsis::fuzz::as_text(data, size), "fuzz.toml");
    (void)mav_uq_model(s.model);
    for (const Distribution& d : s.inputs) (void)d.describe();
  });
}
