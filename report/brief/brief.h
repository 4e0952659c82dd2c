// report/brief/brief.h: the per-event decision briefing: figures, the template's fields, PDF.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compute/assessment/assessment.h"
#include "report/template/markdown_layout.h"

namespace apsis::report {

struct BriefOptions {
  std::string template_dir;  // holds brief.md; empty = the bundled templates/brief
  int render_width = 1000, render_height = 1000;  // the orbits view [px]
};

struct Brief {
  std::string pdf;                    // the document
  nlohmann::json fields;              // what the template was filled with
  std::map<std::string, FigureImage> figures;
  std::vector<std::string> warnings;  // the assessment's and the renderer's
};

// The bundled template folder (templates/brief in the source tree, or $APSIS_TEMPLATE_DIR/brief).
std::string default_brief_template_dir();

// The template's fields: preformatted numbers (units included), names, the verdict.
nlohmann::json brief_fields(const compute::Assessment& a);

// Builds the briefing. Throws InputError for a missing or malformed template.
Brief make_brief(const compute::Assessment& a, const BriefOptions& options = {});

}  // namespace apsis::report
