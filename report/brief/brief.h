// report/brief/brief.h: the per-event decision briefing: figures, the template's fields, PDF.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compute/decision/decision.h"
#include "render/context/gl_context.h"
#include "report/template/markdown_layout.h"

namespace apsis::report {

struct BriefOptions {
  std::string template_dir;  // holds brief.md; empty = the bundled templates/brief
  int render_width = 800, render_height = 800;  // the orbits view [px], 230 dpi at 250 pt
  // The encounter close-up [px]: 4:3 beside the encounter-plane plot.
  int encounter_width = 800, encounter_height = 600;
  // The GL backend of both 3-D views (one context for the briefing, so each view is rendered
  // once and the Earth's mipmaps are built once).
  render::GlBackend gl = render::GlBackend::automatic;
  // Model files of the close-up; empty: the bundled models of the objects' OBJECT_TYPE.
  std::string model_primary, model_secondary;
};

struct Brief {
  std::string pdf;        // the document
  nlohmann::json fields;  // what the template was filled with
  std::map<std::string, FigureImage> figures;
  std::vector<std::string> warnings;  // the assessment's and the renderer's
};

// The bundled template folder (templates/brief in the source tree, or $APSIS_TEMPLATE_DIR/brief).
std::string default_brief_template_dir();

// The template's fields from a decision's JSON form (compute::to_json(Decision), as `apsis
// decide --json` prints it): preformatted numbers (units included), names, the verdict and its
// reasons.
nlohmann::json brief_fields(const nlohmann::json& decision);

// Lays a decision out: page 1 the verdict with its reasons and the key numbers, page 2 the
// scaled Pc (the Kp-Ks map, the one-factor curves, dilution flags D1-D4, the realistic box and,
// with a history, the KS realism test and the trend). Nothing is computed here: the same JSON
// gives the same bytes. Throws InputError for a missing or malformed template, or a decision
// JSON of another schema version or with a missing key (naming `source`).
Brief make_brief(const nlohmann::json& decision, const BriefOptions& options = {},
                 const std::string& source = "decision");

// The same from the struct, through its JSON text (so that `apsis brief EVENT` and `apsis brief
// --decision FILE` lay out exactly the same numbers).
Brief make_brief(const compute::Decision& decision, const BriefOptions& options = {});

// Starts building, on this thread's render lanes (render/context/render_thread.h), what the
// briefing's 3-D views need (the GL context of options.gl, the programs, the Earth maps), and
// returns at once: a caller that will brief soon calls it first and decides the event meanwhile.
// make_brief's views wait for it. Optional: make_brief builds what is missing itself.
void prepare_brief_rendering(const BriefOptions& options = {});

// A decision's JSON as stored, normalised as a file would give it back (non-finite numbers null).
nlohmann::json decision_json(const compute::Decision& decision);

}  // namespace apsis::report
