#include "report/plot/orbits_labels.h"

#include <cairo.h>

#include <algorithm>

#include "report/plot/legend.h"

namespace apsis::report {

LabelledOrbits label_orbits_view(const render::ViewResult& view, const OrbitsLabels& labels,
                                 double width_pt) {
  const double scale = view.image.width / width_pt;  // pixels a point
  Figure fig(width_pt, width_pt * view.image.height / view.image.width, scale);
  cairo_t* cr = fig.cr();
  fig.paint_raster(view.image);

  TextStyle ts;
  ts.size_pt = 7.2;
  ts.color = {0.93, 0.94, 0.96, 1};
  ts.valign = VAlign::middle;
  const auto plate = [&](double x, double y, double w, double h, double alpha) {
    cairo_rectangle(cr, x, y, w, h);
    cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, alpha);
    cairo_fill(cr);
  };

  // Title, a band across the top.
  double top = 0;
  if (!labels.title.empty()) {
    TextStyle title = ts;
    title.size_pt = 8.4;
    title.bold = true;
    title.align = Align::center;
    const std::string markup = escape_markup(labels.title);
    double w = 0, h = 0;
    fig.measure(markup, title, w, h);
    if (w > fig.width() - 8) {  // long names: a smaller title rather than one cut at the edges
      title.size_pt *= (fig.width() - 8) / w;
      fig.measure(markup, title, w, h);
    }
    top = h + 6;
    plate(0, 0, fig.width(), top, 0.72);
    fig.text(fig.width() / 2, top / 2, markup, title);
  }

  // Legend under the title, top left, or top right where the TCA marker would be under it:
  // a line in each object's colour, and the TCA marker.
  const double tx = view.tca_x / scale, ty = view.tca_y / scale;
  // A name longer than the legend can hold is cut (with an ellipsis) on the picture: the
  // briefing's table and the JSON keep it whole.
  const auto shortened = [](const std::string& name) {
    constexpr size_t kMaxChars = 32;
    size_t chars = 0, at = 0;
    for (; at < name.size(); ++at) {
      if ((static_cast<unsigned char>(name[at]) & 0xC0) != 0x80 && ++chars > kMaxChars) break;
    }
    return at < name.size() ? name.substr(0, at) + "\u2026" : name;
  };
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
  LabelledOrbits out;
  out.width_pt = fig.width();
  out.height_pt = fig.height();
  out.texts = fig.texts();
  out.image = fig.image();
  return out;
}

}  // namespace apsis::report
