// Fuzz target: the decision JSON that `apsis brief --decision FILE` reads: parsed as the CLI
// parses it (cli/brief_command.cpp: not JSON is an InputError there), then laid out by
// make_brief, where every key, type and number of a stored decision is read (fields, plots,
// the orbits view, the PDF). The orbits view is rendered at 48 x 48 pixels: the reading is
// what is fuzzed, not the rasteriser.
#include <nlohmann/json.hpp>

#include "report/brief/brief.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const nlohmann::json j = nlohmann::json::parse(apsis::fuzz::as_text(data, size), nullptr,
                                                   /*allow_exceptions=*/false);
    if (j.is_discarded()) return;
    apsis::report::BriefOptions opt;
    opt.render_width = opt.render_height = 48;
    (void)apsis::report::make_brief(j, opt, "fuzz.json");
  });
}
