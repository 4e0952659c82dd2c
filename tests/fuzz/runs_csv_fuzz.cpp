// Fuzz target: a MAV run folder's runs.csv (compute/uq/sample_csv.cpp) for the default MAV
// model, as `apsis mav report` reads it.
#include "compute/mav/mav_uq.h"
#include "compute/uq/sample_csv.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apsis::compute;
  static const UqModel model = mav_uq_model();
  return apsis::fuzz::refuse_only_with_input_error(
      [&] { (void)parse_sample_csv(apsis::fuzz::as_text(data, size), "runs.csv", model); });
}
