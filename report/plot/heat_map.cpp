#include "report/plot/heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "report/plot/colormap.h"

namespace apsis::report {

namespace {
const Color kInk{0.13, 0.13, 0.16, 1};
}  // namespace

void draw_heat_map(Figure& fig, const Axes& ax, const Eigen::ArrayXXd& t, double x_first,
                   double x_last, double y_first, double y_last) {
  const long ny = t.rows(), nx = t.cols();
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, nx, ny);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  cairo_surface_flush(img);
  for (long i = 0; i < ny; ++i) {
    uint32_t* row = reinterpret_cast<uint32_t*>(data + (ny - 1 - i) * stride);  // y up
    for (long j = 0; j < nx; ++j) {
      const Color c = viridis(t(i, j));
      const auto b = [](double v) {
        return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
      };
      row[j] = (b(c.r) << 16) | (b(c.g) << 8) | b(c.b);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_t* cr = fig.cr();
  cairo_save(cr);
  // Node j sits at the centre of pixel j: pixel edges half a step beyond the outer nodes.
  const double px0 = ax.px(x_first), px1 = ax.px(x_last);
  const double py0 = ax.py(y_last), py1 = ax.py(y_first);
  const double sx = (px1 - px0) / (nx - 1), sy = (py1 - py0) / (ny - 1);
  cairo_translate(cr, px0 - 0.5 * sx, py0 - 0.5 * sy);
  cairo_scale(cr, sx, sy);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

void colour_bar(Figure& fig, const Rect& r, double lo, double hi, const std::string& label,
                bool clipped_low) {
  cairo_t* cr = fig.cr();
  const int steps = 128;
  for (int i = 0; i < steps; ++i) {
    const double t0 = double(i) / steps;
    fig.set_color(viridis(t0 + 0.5 / steps));
    cairo_rectangle(cr, r.x, r.y + r.h * (1 - t0 - 1.0 / steps), r.w, r.h / steps + 0.3);
    cairo_fill(cr);
  }
  fig.set_color(kInk);
  cairo_set_line_width(cr, 0.6);
  cairo_rectangle(cr, r.x, r.y, r.w, r.h);
  cairo_stroke(cr);
  TextStyle ts = tick_style();
  ts.valign = VAlign::middle;
  const double span = hi - lo;
  const int step = span > 24 ? 5 : span > 12 ? 2 : 1;
  for (int k = static_cast<int>(std::ceil(lo)); k <= static_cast<int>(std::floor(hi)); ++k) {
    if (k % step != 0) continue;
    const double y = r.y + r.h * (1 - (k - lo) / span);
    cairo_move_to(cr, r.x + r.w, y);
    cairo_line_to(cr, r.x + r.w + 2.5, y);
    cairo_stroke(cr);
    std::string s = std::to_string(k);
    if (k < 0) s = "\xE2\x88\x92" + std::to_string(-k);
    if (clipped_low && k == static_cast<int>(std::ceil(lo))) s = "\xE2\x89\xA4" + s;
    fig.text(r.x + r.w + 4, y, s, ts);
  }
  TextStyle ls = label_style();
  ls.angle_deg = 90;
  ls.align = Align::center;
  ls.valign = VAlign::top;
  fig.text(r.x + r.w + 20, r.y + r.h / 2, label, ls);
}

}  // namespace apsis::report
