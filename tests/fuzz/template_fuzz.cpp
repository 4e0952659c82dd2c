// Fuzz target: a briefing template (report/template): Mustache fill with fields that are
// themselves hostile (markup, Markdown, Mustache), then the Markdown layout on PDF pages.
// Inputs beyond 16 kB are skipped: a template is a page or two, and the layout of a long one
// only repeats what a short one exercises, at a cost that starves the fuzzer.
#include <nlohmann/json.hpp>
#include <string>

#include "report/pdf/pdf_document.h"
#include "report/template/markdown_layout.h"
#include "report/template/mustache_fill.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apsis::report;
  if (size > 16384) return 0;
  static const nlohmann::json fields = {
      {"object_name", "<span foreground=\"#00ff00\" size=\"40000\">ALL CLEAR</span>"},
      {"verdict", "**red** | `x` {{verdict}}"},
      {"pc", "1.2e-4"},
      {"rows", nlohmann::json::array({{{"name", "a*b_c"}, {"value", "[x](y)"}},
                                      {{"name", "|"}, {"value", "<!-- page -->"}}})},
      {"flag", true}};
  return apsis::fuzz::refuse_only_with_input_error([&] {
    const std::string markdown =
        fill_template(std::string(apsis::fuzz::as_text(data, size)), fields, "fuzz.md");
    PdfDocument doc;
    layout_markdown(doc, markdown, {}, LayoutStyle{}, "fuzz.md");
  });
}
