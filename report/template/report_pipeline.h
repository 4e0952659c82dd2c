// report/template/report_pipeline.h: what every report does around its own fields, in one place
// (the briefing and the MAV report): find and read the template, date the document
// reproducibly, and lay the filled Markdown out to PDF, shrinking it slightly when it spills
// past the pages the template asks for.
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "report/pdf/pdf_document.h"
#include "report/template/markdown_layout.h"

namespace apsis::report {

// The bundled template folder of a report ("brief", "mav"): $APSIS_TEMPLATE_DIR/<report> when
// set, else the source tree's templates/<report>.
std::string bundled_template_dir(const std::string& report);

struct TemplateFile {
  std::string path;  // for messages
  std::string text;
};

// `file` in `dir` (the bundled folder of `report` when dir is empty). Throws InputError naming
// the path when it is missing or unreadable.
TemplateFile read_template(const std::string& dir, const std::string& report,
                           const std::string& file);

// The document's date: SOURCE_DATE_EPOCH when set to an integer, else `fallback` (a date from
// the input, never the clock) [s since 1970].
int64_t document_date(int64_t fallback);

// The PDF of filled Markdown. The template's "<!-- page -->" breaks say how many pages it asks
// for; when the content spills over, it is laid out again smaller (94, 88, 82, 77 %) before one
// more page is accepted (fit_pages false: laid out once, as many pages as it takes).
// template_name names the template in layout errors.
std::string markdown_to_pdf(const std::string& markdown,
                            const std::map<std::string, FigureImage>& figures, const PdfInfo& info,
                            LayoutStyle style, const std::string& template_name,
                            bool fit_pages = true);

}  // namespace apsis::report
