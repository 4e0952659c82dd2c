#include "report/plot/encounter_labels.h"

#include <algorithm>
#include <cstdio>

#include "report/plot/legend.h"

namespace apsis::report {

std::string ric_region_text(double ellipsoid_step_s) {
  if (!(ellipsoid_step_s > 0)) return "combined 3\u03c3 tube";
  char buf[80];
  if (ellipsoid_step_s >= 120) {
    std::snprintf(buf, sizeof buf, "combined 3\u03c3 ellipsoid every %.0f min",
                  ellipsoid_step_s / 60);
  } else {
    std::snprintf(buf, sizeof buf, "combined 3\u03c3 ellipsoid every %.3g s", ellipsoid_step_s);
  }
  return buf;
}

LabelledView label_encounter_view(const render::ViewResult& view, const EncounterLabels& labels,
                                  double width_pt) {
  ViewCanvas canvas(view, width_pt);
  Figure& fig = canvas.figure();
  const double scale = canvas.px_per_pt();
  const TextStyle ts = ViewCanvas::text_style();
  const double top = canvas.title_band(labels.title);
  const auto name = [](const std::string& n) { return escape_markup(shortened_name(n, 24)); };
  TextStyle legend_style = ts;
  legend_style.size_pt = 6.4;
  const bool ric = labels.kind == EncounterLabels::Kind::ric;
  const std::vector<LegendRow> rows =
      ric ? std::vector<LegendRow>{{render::kPrimaryColor, name(labels.primary_name) + " (origin)"},
                                   {render::kSecondaryColor,
                                    name(labels.secondary_name) + ": relative track, " +
                                        ric_region_text(view.ric_ellipsoid_step_s)}}
          : std::vector<LegendRow>{{render::kPrimaryColor,
                                    name(labels.primary_name) + ": 1\u03c3, 3\u03c3 ellipsoids"},
                                   {render::kSecondaryColor,
                                    name(labels.secondary_name) + ": 1\u03c3, 3\u03c3 ellipsoids"}};
  LegendLayout at;
  at.y = top + 4;
  draw_legend(fig, rows, legend_style, at);

  // The view's labels, centred on their points, on small dark plates.
  TextStyle mark = ts;
  mark.size_pt = 6.6;
  mark.bold = true;
  mark.align = Align::center;
  for (const render::ViewLabel& l : view.labels) {
    const std::string markup = escape_markup(l.text);
    double w = 0, h = 0;
    fig.measure(markup, mark, w, h);
    const double x = std::clamp(l.x / scale, w / 2 + 2, fig.width() - w / 2 - 2);
    const double y = std::clamp(l.y / scale, top + h / 2 + 2, fig.height() - h / 2 - 2);
    canvas.plate(x - w / 2 - 1.5, y - h / 2 - 0.5, w + 3, h + 1, 0.55);
    TextStyle s = mark;
    s.color = {l.color[0], l.color[1], l.color[2], 1};
    fig.text(x, y, markup, s);
  }
  // Bottom right, clear of the scale bar at the bottom left (at most a quarter of the width
  // from 22 px in: render/views' nice_length_at_most(0.25 width)).
  canvas.bottom_note(
      fig.width() - 6,
      ric ? std::string("primary's rotating RIC frame, two-body; ") +
                (view.ric_ellipsoid_step_s > 0 ? "ellipsoids" : "tube") +
                ": covariance at TCA; white sphere: hard-body radius"
          : std::string("primary's RTN frame at TCA; white sphere: hard-body radius"),
      Align::right, 0.68 * fig.width());
  return canvas.finish();
}

}  // namespace apsis::report
