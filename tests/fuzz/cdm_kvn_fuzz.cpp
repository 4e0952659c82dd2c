// Fuzz target: a CDM in KVN (compute/ccsds/kvn_lexer.cpp and the CDM builder), through the
// event, Foster's Pc and the JSON that `apsis pc --json` prints.
#include "tests/fuzz/cdm_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return apsis::fuzz::refuse_only_with_input_error(
      [&] { apsis::fuzz::read_cdm_as_pc_does(apsis::fuzz::as_text(data, size)); });
}
