// `apsis render EVENT --view orbits|encounter -o OUT.png [--size WxH] [--plain] [--gl BACKEND]
// [--model-primary FILE] [--model-secondary FILE]`: an off-screen 3-D view, with the title and
// legend the briefing's figure has (report/plot/orbits_labels.h, encounter_labels.h).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "compute/core/input_error.h"
#include "render/context/gl_context.h"
#include "render/image/rgb_image.h"
#include "render/views/encounter_view.h"
#include "render/views/orbits_view.h"
#include "render/views/ric_view.h"
#include "report/plot/encounter_labels.h"
#include "report/plot/orbits_labels.h"

namespace apsis::cli {

namespace {
struct RenderArgs {
  EventOptions event;
  std::string view = "orbits";
  std::string out;
  std::string size = "1024x768";
  bool plain = false;
  std::string gl;  // osmesa, egl, auto; empty: $APSIS_GL, else auto
  std::string model_primary, model_secondary;
};

void parse_size(const std::string& s, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') ||
      a < 16 || b < 16 || a > 8192 || b > 8192) {
    throw InputError("--size: expected WIDTHxHEIGHT with 16..8192 pixels a side, got '" + s + "'");
  }
  w = a;
  h = b;
}
}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("render", "draw an off-screen 3-D view of one event as PNG");
  auto a = std::make_shared<RenderArgs>();
  a->event.add_to(*sub, false);
  sub->add_option("--view", a->view, "the view to draw")
      ->capture_default_str()
      ->check(CLI::IsMember({"orbits", "encounter", "ric"}));
  sub->add_option("-o,--output", a->out, "output PNG file")->required();
  sub->add_option("--size", a->size, "image size WIDTHxHEIGHT [px]")->capture_default_str();
  sub->add_flag("--plain", a->plain, "the view alone, without the title and legend");
  add_gl_option(*sub, a->gl);
  add_model_options(*sub, a->model_primary, a->model_secondary);
  sub->footer("Example: apsis render data/events/default.cdm --view orbits -o out/orbits.png");
  return [a]() {
    int w = 0, h = 0;
    parse_size(a->size, w, h);
    const compute::Conjunction c = a->event.load();
    render::ViewOptions vo;
    vo.width = w;
    vo.height = h;
    const std::unique_ptr<render::GlContext> ctx = render::create_offscreen_context(
        a->gl.empty() ? render::gl_backend_from_environment() : render::parse_gl_backend(a->gl));
    if (a->view == "encounter" || a->view == "ric") {
      const bool ric = a->view == "ric";
      render::EncounterViewInput in = render::encounter_input(c);
      in.primary_model = a->model_primary;
      in.secondary_model = a->model_secondary;
      const render::ViewResult r =
          ric ? render::render_ric_view(*ctx, in, vo) : render::render_encounter_view(*ctx, in, vo);
      if (a->plain) {
        render::write_png(a->out, r.image);
      } else {
        render::write_png(a->out,
                          report::label_encounter_view(
                              r,
                              {(ric ? "Relative motion around TCA: " : "Close approach at TCA: ") +
                                   c.primary.name + " and " + c.secondary.name,
                               c.primary.name, c.secondary.name,
                               ric ? report::EncounterLabels::Kind::ric
                                   : report::EncounterLabels::Kind::encounter},
                              std::max(250.0, w / 2.0))
                              .image);
      }
      std::printf("%s\n", a->out.c_str());
      return 0;
    }
    const render::ViewResult r = render::render_orbits_view(*ctx, render::orbits_input(c), vo);
    for (const auto& warning : r.warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    if (a->plain) {
      render::write_png(a->out, r.image);
    } else {
      // Labels at 2 px a point (as the briefing prints), on a canvas no narrower than the
      // briefing's 250 pt figure, so a small PNG keeps its labels readable.
      const report::LabelledView fig = report::label_orbits_view(
          r, {c.primary.name + " and " + c.secondary.name, c.primary.name, c.secondary.name, c.tca},
          std::max(250.0, w / 2.0));
      render::write_png(a->out, fig.image);
    }
    std::printf("%s\n", a->out.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
