#include "report/plot/legend.h"

#include <cairo.h>

#include <algorithm>

namespace apsis::report {

double legend_width(Figure& fig, const std::vector<LegendRow>& rows, const TextStyle& style,
                    const LegendLayout& l) {
  if (l.plate_width > 0) return l.plate_width;
  double text_w = 0;
  for (const LegendRow& r : rows) {
    double w = 0, h = 0;
    fig.measure(r.markup, style, w, h);
    text_w = std::max(text_w, w);
  }
  return l.sample + 14 + text_w;  // 4 pt before the sample, 4 after, 6 after the text
}

DrawnText draw_legend(Figure& fig, const std::vector<LegendRow>& rows, const TextStyle& style,
                      const LegendLayout& l) {
  cairo_t* cr = fig.cr();
  const double width = legend_width(fig, rows, style, l);
  const double height = rows.size() * l.row + 6;
  cairo_rectangle(cr, l.x, l.y, width, height);
  cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, 0.6);
  cairo_fill(cr);
  double y = l.y + 6.5;
  const double mid = l.x + 4 + 0.5 * l.sample;
  for (const LegendRow& r : rows) {
    if (r.symbol == LegendRow::Symbol::tca_marker) {
      cairo_set_source_rgb(cr, r.rgb[0], r.rgb[1], r.rgb[2]);
      cairo_arc(cr, mid, y, 1.5, 0, 6.283185307179586);
      cairo_fill(cr);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.95);
      cairo_set_line_width(cr, 1.0);
      cairo_arc(cr, mid, y, 3.6, 0, 6.283185307179586);
      cairo_stroke(cr);
    } else {
      cairo_set_source_rgb(cr, r.rgb[0], r.rgb[1], r.rgb[2]);
      cairo_set_line_width(cr, l.line_width);
      cairo_move_to(cr, l.x + 4, y);
      cairo_line_to(cr, l.x + 4 + l.sample, y);
      cairo_stroke(cr);
    }
    fig.text(l.x + 8 + l.sample, y, r.markup, style);
    y += l.row;
  }
  return {"", l.x, l.y, l.x + width, l.y + height};
}

}  // namespace apsis::report
