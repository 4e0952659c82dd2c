#include "report/plot/figure.h"

#include <pango/pangocairo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "report/text/fonts.h"

namespace apsis::report {

Color hex(const char* s, double alpha) {
  const unsigned v = static_cast<unsigned>(std::strtoul(s + (s[0] == '#' ? 1 : 0), nullptr, 16));
  return {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0, alpha};
}

Figure::Figure(double width_pt, double height_pt, double scale)
    : width_(width_pt), height_(height_pt), scale_(scale) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                        static_cast<int>(std::lround(width_pt * scale)),
                                        static_cast<int>(std::lround(height_pt * scale)));
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cairo: cannot create an image surface");
  }
  cr_ = cairo_create(surface_);
  cairo_scale(cr_, scale, scale);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Figure::~Figure() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

namespace {
PangoLayout* layout_for(cairo_t* cr, const std::string& markup, const TextStyle& st) {
  PangoLayout* layout = pango_cairo_create_layout(cr);
  // Hinting off and metrics unhinted: text then scales exactly with the canvas, so a figure
  // drawn at scale 1 and 2 has the same layout.
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(pango_layout_get_context(layout), fo);
  cairo_font_options_destroy(fo);
  PangoFontDescription* fd = pango_font_description_new();
  pango_font_description_set_family(fd, kFontFamily);
  pango_font_description_set_absolute_size(fd, st.size_pt * PANGO_SCALE);
  pango_font_description_set_weight(fd, st.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_font_description_set_style(fd, st.italic ? PANGO_STYLE_OBLIQUE : PANGO_STYLE_NORMAL);
  pango_layout_set_font_description(layout, fd);
  pango_font_description_free(fd);
  pango_layout_set_markup(layout, markup.c_str(), -1);
  return layout;
}
}  // namespace

void Figure::measure(const std::string& markup, const TextStyle& st, double& w, double& h) {
  PangoLayout* layout = layout_for(cr_, markup, st);
  int pw = 0, ph = 0;
  pango_layout_get_size(layout, &pw, &ph);
  w = static_cast<double>(pw) / PANGO_SCALE;
  h = static_cast<double>(ph) / PANGO_SCALE;
  g_object_unref(layout);
}

double Figure::text(double x, double y, const std::string& markup, const TextStyle& st) {
  PangoLayout* layout = layout_for(cr_, markup, st);
  int pw = 0, ph = 0;
  pango_layout_get_size(layout, &pw, &ph);
  const double w = static_cast<double>(pw) / PANGO_SCALE, h = static_cast<double>(ph) / PANGO_SCALE;
  const double baseline = static_cast<double>(pango_layout_get_baseline(layout)) / PANGO_SCALE;
  double dx = 0, dy = 0;
  if (st.align == Align::center) dx = -w / 2;
  if (st.align == Align::right) dx = -w;
  switch (st.valign) {
    case VAlign::top:
      dy = 0;
      break;
    case VAlign::middle:
      dy = -h / 2;
      break;
    case VAlign::baseline:
      dy = -baseline;
      break;
    case VAlign::bottom:
      dy = -h;
      break;
  }
  {
    // The box's corners, rotated about the anchor as Cairo will draw them (y down).
    const double a = -st.angle_deg * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
    DrawnText t{markup, 1e300, 1e300, -1e300, -1e300};
    for (const double cx : {dx, dx + w}) {
      for (const double cy : {dy, dy + h}) {
        const double X = x + c * cx - s * cy, Y = y + s * cx + c * cy;
        t.x0 = std::min(t.x0, X);
        t.x1 = std::max(t.x1, X);
        t.y0 = std::min(t.y0, Y);
        t.y1 = std::max(t.y1, Y);
      }
    }
    texts_.push_back(std::move(t));
  }
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  if (st.angle_deg != 0) cairo_rotate(cr_, -st.angle_deg * M_PI / 180.0);
  cairo_move_to(cr_, dx, dy);
  set_color(st.color);
  pango_cairo_show_layout(cr_, layout);
  cairo_new_path(cr_);
  cairo_restore(cr_);
  g_object_unref(layout);
  return w;
}

void Figure::paint_raster(const render::RgbImage& src) {
  if (src.width <= 0 || src.height <= 0) return;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, src.width, src.height);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int y = 0; y < src.height; ++y) {  // RGB to Cairo's native-endian xRGB
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(y) * stride);
    const uint8_t* in = src.row(y);
    for (int x = 0; x < src.width; ++x) {
      row[x] = (static_cast<uint32_t>(in[3 * x]) << 16) |
               (static_cast<uint32_t>(in[3 * x + 1]) << 8) | in[3 * x + 2];
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr_);
  cairo_scale(cr_, width_ / src.width, height_ / src.height);
  cairo_set_source_surface(cr_, img, 0, 0);
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(img);
}

render::RgbImage Figure::image() {
  cairo_surface_flush(surface_);
  const int w = cairo_image_surface_get_width(surface_),
            h = cairo_image_surface_get_height(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  render::RgbImage img(w, h);
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    uint8_t* dst = img.row(y);
    for (int x = 0; x < w; ++x) {
      // Premultiplied ARGB onto white: c + (1 - a) * 255.
      const uint32_t p = row[x];
      const unsigned a = p >> 24;
      dst[3 * x + 0] = static_cast<uint8_t>(((p >> 16) & 255) + (255 - a));
      dst[3 * x + 1] = static_cast<uint8_t>(((p >> 8) & 255) + (255 - a));
      dst[3 * x + 2] = static_cast<uint8_t>((p & 255) + (255 - a));
    }
  }
  return img;
}

bool overlaps(const DrawnText& a, const DrawnText& b, double slack) {
  return std::min(a.x1, b.x1) - std::max(a.x0, b.x0) > slack &&
         std::min(a.y1, b.y1) - std::max(a.y0, b.y0) > slack;
}

std::string Figure::png() { return render::encode_png(image()); }

std::string escape_markup(const std::string& text) {
  gchar* valid = g_utf8_make_valid(text.data(), static_cast<gssize>(text.size()));
  gchar* escaped = g_markup_escape_text(valid, -1);
  std::string out(escaped);
  g_free(escaped);
  g_free(valid);
  return out;
}

}  // namespace apsis::report
