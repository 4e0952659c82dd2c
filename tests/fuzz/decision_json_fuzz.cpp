// Fuzz target: the decision JSON that `apsis brief --decision FILE` reads: parsed as the CLI
// parses it (cli/brief_command.cpp: not JSON is an InputError there), then laid out by
// make_brief, where every key, type and number of a stored decision is read (fields, plots,
// the 3-D views, the PDF). The views are rendered at 48 x 48 and 64 x 48 pixels: the reading
// is what is fuzzed, not the rasteriser (at the briefing's 800 x 600 the close-up alone took a
// fifth of a full input's time under the sanitizers).
#include <nlohmann/json.hpp>

#include "render/context/gl_context.h"
#include "render/context/render_thread.h"
#include "report/brief/brief.h"
#include "tests/fuzz/fuzz_input.h"

// Mesa's GL driver is loaded (dlopen) by the first context of a process, and one of its
// initialisers keeps 48 bytes (seen with fast_unwind_on_malloc=0: malloc under
// swrast_dri.so's ELF constructor, called from dlopen in eglInitialize) that LeakSanitizer
// counts as leaked by the first input that renders, when that input renders on a worker thread
// (make_brief draws its views on std::async threads). The display is never terminated, so the
// driver is loaded once a process; creating this thread's context before the first input loads
// it outside every input. (The driver made another such allocation later in a long run, on an
// input that renders nothing: tests/fuzz/lsan.supp suppresses swrast_dri.so for that.)
//
// The render lanes' contexts, programs and Earth maps are built here too, and waited for, so
// that the first input that renders is not timed with them (under the sanitizers that is
// seconds, against the 10 s a unit may take).
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  (void)apsis::render::thread_offscreen_context(apsis::render::gl_backend_from_environment());
  apsis::report::prepare_brief_rendering();
  for (int lane = 0; lane < apsis::render::kRenderLanes; ++lane) {
    apsis::render::this_thread_render_thread(lane).run([] {}).get();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const nlohmann::json j = nlohmann::json::parse(apsis::fuzz::as_text(data, size), nullptr,
                                                   /*allow_exceptions=*/false);
    if (j.is_discarded()) return;
    apsis::report::BriefOptions opt;
    opt.render_width = opt.render_height = 48;
    opt.encounter_width = 64;
    opt.encounter_height = 48;
    (void)apsis::report::make_brief(j, opt, "fuzz.json");
  });
}
