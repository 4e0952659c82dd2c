#include "report/plot/encounter_labels.h"

#include <cairo.h>

#include <algorithm>

#include "report/plot/legend.h"

namespace apsis::report {

LabelledOrbits label_encounter_view(const render::ViewResult& view, const EncounterLabels& labels,
                                    double width_pt) {
  const double scale = view.image.width / width_pt;  // pixels a point
  Figure fig(width_pt, width_pt * view.image.height / view.image.width, scale);
  cairo_t* cr = fig.cr();
  fig.paint_raster(view.image);

  TextStyle ts;
  ts.size_pt = 7.2;
  ts.color = {0.93, 0.94, 0.96, 1};
  ts.valign = VAlign::middle;
  double top = 0;
  if (!labels.title.empty()) {
    TextStyle title = ts;
    title.size_pt = 8.4;
    title.bold = true;
    title.align = Align::center;
    const std::string markup = escape_markup(labels.title);
    double w = 0, h = 0;
    fig.measure(markup, title, w, h);
    if (w > fig.width() - 8) title.size_pt *= (fig.width() - 8) / w;
    fig.measure(markup, title, w, h);
    top = h + 6;
    cairo_rectangle(cr, 0, 0, fig.width(), top);
    cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, 0.72);
    cairo_fill(cr);
    fig.text(fig.width() / 2, top / 2, markup, title);
  }
  const auto shortened = [](const std::string& name) {
    constexpr size_t kMaxChars = 24;
    size_t chars = 0, at = 0;
    for (; at < name.size(); ++at) {
      if ((static_cast<unsigned char>(name[at]) & 0xC0) != 0x80 && ++chars > kMaxChars) break;
    }
    return at < name.size() ? name.substr(0, at) + "\u2026" : name;
  };
  TextStyle legend_style = ts;
  legend_style.size_pt = 6.4;
  const bool ric = labels.kind == EncounterLabels::Kind::ric;
  const std::vector<LegendRow> rows =
      ric ? std::vector<LegendRow>{{render::kPrimaryColor,
                                    escape_markup(shortened(labels.primary_name)) + " (origin)"},
                                   {render::kSecondaryColor,
                                    escape_markup(shortened(labels.secondary_name)) +
                                        ": relative track, combined 3\u03c3 tube"}}
          : std::vector<LegendRow>{
                {render::kPrimaryColor,
                 escape_markup(shortened(labels.primary_name)) + ": 1\u03c3, 3\u03c3 ellipsoids"},
                {render::kSecondaryColor, escape_markup(shortened(labels.secondary_name)) +
                                              ": 1\u03c3, 3\u03c3 ellipsoids"}};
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
    cairo_rectangle(cr, x - w / 2 - 1.5, y - h / 2 - 0.5, w + 3, h + 1);
    cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, 0.55);
    cairo_fill(cr);
    TextStyle s = mark;
    s.color = {l.color[0], l.color[1], l.color[2], 1};
    fig.text(x, y, markup, s);
  }
  TextStyle note = ts;
  note.size_pt = 6;
  note.color = {0.70, 0.73, 0.80, 1};
  note.valign = VAlign::bottom;
  note.align = Align::right;
  fig.text(fig.width() - 6, fig.height() - 5,
           ric ? "primary's rotating RIC frame, two-body; tube: covariance at TCA; white sphere: "
                 "hard-body radius"
               : "primary's RTN frame at TCA; white sphere: hard-body radius",
           note);
  LabelledOrbits out;
  out.width_pt = fig.width();
  out.height_pt = fig.height();
  out.texts = fig.texts();
  out.image = fig.image();
  return out;
}

}  // namespace apsis::report
