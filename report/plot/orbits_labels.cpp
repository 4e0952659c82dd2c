#include "report/plot/orbits_labels.h"

#include <algorithm>

#include "report/plot/legend.h"

namespace apsis::report {

LabelledView label_orbits_view(const render::ViewResult& view, const OrbitsLabels& labels,
                               double width_pt) {
  ViewCanvas canvas(view, width_pt);
  Figure& fig = canvas.figure();
  const double scale = canvas.px_per_pt();
  const TextStyle ts = ViewCanvas::text_style();
  const auto plate = [&](double x, double y, double w, double h, double alpha) {
    canvas.plate(x, y, w, h, alpha);
  };
  const double top = canvas.title_band(labels.title);

  // Legend under the title, top left, or top right where the TCA marker would be under it:
  // a line in each object's colour, and the TCA marker.
  const double tx = view.tca_x / scale, ty = view.tca_y / scale;
  // A name longer than the legend can hold is cut (with an ellipsis) on the picture.
  const auto shortened = [](const std::string& name) { return shortened_name(name, 32); };
  const std::vector<LegendRow> rows = {
      {render::kPrimaryColor, escape_markup(shortened(labels.primary_name)) + " (primary)"},
      {render::kSecondaryColor, escape_markup(shortened(labels.secondary_name)) + " (secondary)"},
      {render::kPrimaryColor, "closest approach (TCA)", LegendRow::Symbol::tca_marker}};
  LegendLayout at;
  at.y = top + 4;
  const double lw0 = legend_width(fig, rows, ts, at);
  const double lh0 = rows.size() * at.row + 6;
  if (tx < at.x + lw0 + 8 && ty < at.y + lh0 + 8) at.x = std::max(4.0, fig.width() - 4 - lw0);
  const DrawnText legend = draw_legend(fig, rows, ts, at);
  const auto overlaps_legend = [&](double x0, double x1, double y0, double y1) {
    return x0 < legend.x1 && x1 > legend.x0 && y0 < legend.y1 && y1 > legend.y0;
  };

  // The TCA label on a dark plate (readable over land and cloud), beside the marker, on the
  // side with room, and never under the legend or the title.
  TextStyle tca_style = ts;
  tca_style.bold = true;
  tca_style.align = Align::left;
  const std::string label = "TCA " + labels.tca.iso(0).substr(11) + " UTC";
  double lw = 0, lh = 0;
  fig.measure(label, tca_style, lw, lh);
  const bool right_half = tx > fig.width() * 0.6;
  double lx = right_half ? tx - 8 - lw : tx + 8, ly = ty - 8;
  lx = std::clamp(lx, 3.0, fig.width() - lw - 3);
  const auto label_on_legend = [&](double yy) {
    return overlaps_legend(lx - 2.5, lx + lw + 2.5, yy - lh / 2 - 2, yy + lh / 2 + 2);
  };
  const auto inside = [&](double yy) {
    return std::clamp(yy, top + lh / 2 + 3, fig.height() - lh / 2 - 14);
  };
  ly = inside(ly);
  if (label_on_legend(ly)) ly = inside(ty + 10);                 // below the marker instead
  if (label_on_legend(ly)) ly = inside(legend.y1 + lh / 2 + 3);  // still on it: below the legend
  plate(lx - 2.5, ly - lh / 2 - 1.5, lw + 5, lh + 3, 0.72);
  fig.text(lx, ly, label, tca_style);

  TextStyle note = ts;
  note.size_pt = 6;
  note.color = {0.70, 0.73, 0.80, 1};
  note.valign = VAlign::bottom;
  fig.text(8, fig.height() - 5, "faint: behind the Earth", note);
  if (view.orbits_coincide) {
    fig.text(8, fig.height() - 14,
             "the orbits coincide at this scale: the secondary's hides the primary's", note);
  }
  return canvas.finish();
}

}  // namespace apsis::report
