// report/plot/figure.h: a Cairo image surface with Pango text, the canvas of every 2-D plot.
#pragma once
#include <cairo.h>

#include <string>
#include <vector>

#include "render/image/rgb_image.h"

namespace apsis::report {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};
Color hex(const char* rrggbb, double alpha = 1.0);  // "#21918c"

enum class Align { left, center, right };
enum class VAlign { top, middle, baseline, bottom };

struct TextStyle {
  double size_pt = 10;  // at scale 1 (1 pt = 1 px at 72 dpi)
  bool bold = false;
  bool italic = false;
  Color color{0.1, 0.1, 0.12, 1};
  Align align = Align::left;
  VAlign valign = VAlign::baseline;
  double angle_deg = 0;  // counter-clockwise rotation about the anchor
};

// Where a text landed: its markup and its bounding box on the figure (rotation included) [pt].
struct DrawnText {
  std::string markup;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // y down
};

class Figure {
 public:
  // A canvas of width x height points, rasterised at `scale` pixels a point (2 for print).
  Figure(double width_pt, double height_pt, double scale = 2.0);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  cairo_t* cr() { return cr_; }
  double width() const { return width_; }
  double height() const { return height_; }

  // Text at (x, y) [pt]; returns its width [pt]. Markup is Pango markup (<b>, <sub>, ...).
  double text(double x, double y, const std::string& markup, const TextStyle& style);
  // Size [pt] of a text without drawing it.
  void measure(const std::string& markup, const TextStyle& style, double& w, double& h);

  // Every text drawn so far, in order: lets tests check that labels neither overlap nor leave
  // the canvas, which a golden image can only show to someone looking.
  const std::vector<DrawnText>& texts() const { return texts_; }

  void set_color(const Color& c) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, c.a); }
  // Paints an RGB raster (a 3-D render) over the whole figure, scaled to its size.
  void paint_raster(const render::RgbImage& img);
  render::RgbImage image();  // flattened onto white
  std::string png();         // PNG bytes of image()

 private:
  double width_, height_, scale_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::vector<DrawnText> texts_;
};

// Plain text as Pango markup: bytes that are not UTF-8 become U+FFFD (a Latin-1 OBJECT_NAME),
// then &, <, >, ' and " become entities (g_markup_escape_text), so that a name such as
// "R&D SAT <1>" shows as written instead of failing to parse.
std::string escape_markup(const std::string& text);

// Whether two drawn texts' boxes overlap by more than `slack` [pt] in both directions.
bool overlaps(const DrawnText& a, const DrawnText& b, double slack = 0.0);

}  // namespace apsis::report
