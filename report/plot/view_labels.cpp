#include "report/plot/view_labels.h"

#include <cairo.h>

namespace apsis::report {

ViewCanvas::ViewCanvas(const render::ViewResult& view, double width_pt)
    : figure_(width_pt, width_pt * view.image.height / view.image.width,
              view.image.width / width_pt),
      px_per_pt_(view.image.width / width_pt) {
  figure_.paint_raster(view.image);
}

TextStyle ViewCanvas::text_style() {
  TextStyle ts;
  ts.size_pt = 7.2;
  ts.color = {0.93, 0.94, 0.96, 1};
  ts.valign = VAlign::middle;
  return ts;
}

void ViewCanvas::plate(double x, double y, double w, double h, double alpha) {
  cairo_t* cr = figure_.cr();
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, alpha);
  cairo_fill(cr);
}

double ViewCanvas::title_band(const std::string& title) {
  if (title.empty()) return 0;
  TextStyle style = text_style();
  style.size_pt = 8.4;
  style.bold = true;
  style.align = Align::center;
  const std::string markup = escape_markup(title);
  double w = 0, h = 0;
  figure_.measure(markup, style, w, h);
  if (w > figure_.width() - 8) {
    style.size_pt *= (figure_.width() - 8) / w;
    figure_.measure(markup, style, w, h);
  }
  const double band = h + 6;
  plate(0, 0, figure_.width(), band, 0.72);
  figure_.text(figure_.width() / 2, band / 2, markup, style);
  return band;
}

void ViewCanvas::bottom_note(double x, const std::string& text, Align align, double max_width_pt) {
  TextStyle note = text_style();
  note.size_pt = 6;
  note.color = {0.70, 0.73, 0.80, 1};
  note.valign = VAlign::bottom;
  note.align = align;
  const std::string markup = escape_markup(text);
  double w = 0, h = 0;
  figure_.measure(markup, note, w, h);
  const size_t split = text.find("; ");
  if (w <= max_width_pt || split == std::string::npos) {
    figure_.text(x, figure_.height() - 5, markup, note);
    return;
  }
  figure_.text(x, figure_.height() - 5 - h, escape_markup(text.substr(0, split + 1)), note);
  figure_.text(x, figure_.height() - 5, escape_markup(text.substr(split + 2)), note);
}

LabelledView ViewCanvas::finish() {
  LabelledView out;
  out.width_pt = figure_.width();
  out.height_pt = figure_.height();
  out.texts = figure_.texts();
  out.image = figure_.image();
  return out;
}

std::string shortened_name(const std::string& name, std::size_t max_chars) {
  std::size_t chars = 0, at = 0;
  for (; at < name.size(); ++at) {
    if ((static_cast<unsigned char>(name[at]) & 0xC0) != 0x80 && ++chars > max_chars) break;
  }
  return at < name.size() ? name.substr(0, at) + "\u2026" : name;
}

}  // namespace apsis::report
