// report/brief/brief.h: the per-event decision briefing: figures, the template's fields, PDF.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compute/assessment/assessment.h"
#include "compute/conjunction/conjunction.h"
#include "report/template/markdown_layout.h"

namespace apsis::report {

struct BriefOptions {
  std::string template_dir;  // holds brief.md; empty = the bundled templates/brief
  int render_width = 1000, render_height = 1000;  // the orbits view [px]
  // The event's CDM history (the briefed CDM may be among them): with 3 or more, the second
  // page gains the KS realism test of both objects, the realistic box it gives, and the trend.
  std::vector<compute::Conjunction> history;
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


// Builds the briefing: page 1 the decision, page 2 scaled Pc (the Kp-Ks map, the one-factor
// curves, dilution flags D1-D4, the realistic box and, with a history, the KS realism test and
// the trend). The verdict is raised to what the realistic box's maximum Pc reaches (never
// lowered), with the reason in one line. Throws InputError for a missing or malformed template.
Brief make_brief(const compute::Assessment& a, const BriefOptions& options = {});

}  // namespace apsis::report
