#include "report/template/report_pipeline.h"

#include <cstdlib>
#include <filesystem>

#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/time/epoch.h"

#ifndef APSIS_TEMPLATE_DIR
#define APSIS_TEMPLATE_DIR "templates"
#endif

namespace apsis::report {

namespace fs = std::filesystem;

std::string bundled_template_dir(const std::string& report) {
  if (const char* env = std::getenv("APSIS_TEMPLATE_DIR"); env && *env) {
    return (fs::path(env) / report).string();
  }
  return (fs::path(APSIS_TEMPLATE_DIR) / report).string();
}

TemplateFile read_template(const std::string& dir, const std::string& report,
                           const std::string& file) {
  const fs::path folder = dir.empty() ? fs::path(bundled_template_dir(report)) : fs::path(dir);
  const fs::path p = folder / file;
  if (!fs::exists(p)) {
    throw InputError(p.string(), 0, "",
                     "no " + report + " template here (--template DIR needs " + file + ")");
  }
  // 16 MiB: a template is a few kilobytes of Markdown.
  return {p.string(), compute::read_input_file(p.string(), std::size_t{16} << 20, "template")};
}

int64_t document_date(int64_t fallback) { return compute::source_date_epoch().value_or(fallback); }

std::string markdown_to_pdf(const std::string& markdown,
                            const std::map<std::string, FigureImage>& figures, const PdfInfo& info,
                            LayoutStyle style, const std::string& template_name, bool fit_pages) {
  int pages = 1;
  for (size_t at = markdown.find("<!-- page -->"); at != std::string::npos;
       at = markdown.find("<!-- page -->", at + 1)) {
    ++pages;
  }
  // Only the accepted layout is saved: saving deflates every image and font, most of a
  // layout's cost, so a rejected attempt stops at counting its pages.
  const double scales[] = {1.0, 0.94, 0.88, 0.82, 0.77};
  for (const double scale : scales) {
    PdfDocument doc;
    doc.set_info(info);
    style.scale = scale;
    layout_markdown(doc, markdown, figures, style, template_name);
    if (!fit_pages || doc.page_count() <= pages || scale == scales[4]) return doc.bytes();
  }
  return {};
}

}  // namespace apsis::report
