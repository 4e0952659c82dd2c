// `apsis brief EVENT -o OUT.pdf` and `apsis brief --decision FILE.json -o OUT.pdf`: the decision
// briefing, decided here or laid out from a stored decision (`apsis decide --json`).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "report/brief/brief.h"

namespace apsis::cli {

namespace {
struct BriefArgs {
  EventOptions event;
  MethodOptions methods;
  std::string out;
  std::string template_dir;
  std::string decision;
  std::vector<std::string> history;
  MassOptions masses;
  std::string gl;  // osmesa, egl, auto; empty: $APSIS_GL, else auto
  std::string model_primary, model_secondary;
};

nlohmann::json read_decision(const std::string& path) {
  // A decision is about 1 MB (the 81 x 81 map); 256 MiB bounds a 512 x 512 one with room.
  const std::string text = compute::read_input_file(path, std::size_t{256} << 20, "decision JSON");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann counts bytes; the line is what a person looks for.
    const size_t at = std::min(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    throw InputError(path, line, "", std::string("not JSON: ") + e.what());
  }
}
}  // namespace

std::function<int()> add_brief_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("brief", "write the decision briefing of one event as PDF");
  auto a = std::make_shared<BriefArgs>();
  a->event.add_to(*sub, true, false);
  a->methods.add_to(*sub, "fast");
  a->masses.add_to(*sub);
  sub->add_option("-o,--output", a->out, "output PDF file")->required();
  sub->add_option("--template", a->template_dir,
                  "template folder holding brief.md (default: the bundled templates/brief)");
  sub->add_option("--history", a->history,
                  "the event's earlier CDMs (or a folder of them): the second page gains the KS "
                  "realism test, the realistic box and the trend");
  sub->add_option("--decision", a->decision,
                  "lay out a stored decision (apsis decide EVENT --json > FILE) instead of "
                  "deciding an EVENT: the same bytes as apsis brief EVENT");
  add_gl_option(*sub, a->gl);
  add_model_options(*sub, a->model_primary, a->model_secondary);
  sub->footer(
      "Example: apsis brief data/events/default.cdm -o out/brief.pdf\n"
      "         apsis brief data/events/casi/series-leo/leo000000/leo000000_018.cdm "
      "--history data/events/casi/series-leo/leo000000 -o out/series.pdf\n"
      "         apsis decide data/events/default.cdm --json > d.json && "
      "apsis brief --decision d.json -o out/brief.pdf\n"
      "Methods: 'fast' (default) runs every analytic 2-D method; hall3d and the Monte "
      "Carlo methods run when the usage checks call for them; 'all' runs every method.");
  return [a]() {
    report::BriefOptions bo;
    bo.template_dir = a->template_dir;
    bo.gl = a->gl.empty() ? render::gl_backend_from_environment() : render::parse_gl_backend(a->gl);
    bo.model_primary = a->model_primary;
    bo.model_secondary = a->model_secondary;
    // The GL context, the shaders and the Earth maps are built on the render thread while the
    // event is decided (or its decision read) here.
    report::prepare_brief_rendering(bo);
    report::Brief b;
    if (!a->decision.empty()) {
      if (!a->event.path.empty()) {
        throw InputError("--decision lays out a stored decision: give it or an EVENT, not both");
      }
      b = report::make_brief(read_decision(a->decision), bo, a->decision);
    } else {
      if (a->event.path.empty()) throw InputError("brief: give an EVENT (CDM) or --decision FILE");
      b = report::make_brief(decide_event(a->event, a->methods, a->history, a->masses), bo);
    }
    for (const auto& w : b.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    write_file_atomically(a->out, b.pdf);
    std::printf("%s\n", a->out.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
