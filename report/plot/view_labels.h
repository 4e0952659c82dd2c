// report/plot/view_labels.h: labelling a GL view (render/views) with text: the canvas the
// view's picture is painted on, its title band, dark plates under labels, names shortened for
// a legend, and the labelled picture that comes out. The orbits view (orbits_labels.h) and the
// close-up and RIC views (encounter_labels.h) are drawn with it. Text is Pango on the report
// layer's Cairo canvas (report/plot/figure.h): render draws with OpenGL alone and links no text
// library, and a render -> report dependency would run the layers backwards.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "render/image/rgb_image.h"
#include "render/views/view.h"
#include "report/plot/figure.h"

namespace apsis::report {

struct LabelledView {
  render::RgbImage image;  // the view's size in pixels
  double width_pt = 0, height_pt = 0;
  std::vector<DrawnText> texts;  // every label, for layout checks
};

// The view's picture on a canvas `width_pt` wide (text sizes are in points of it: the
// briefing lays a figure out 250 pt wide, so the labels have the same size on the page and,
// relative to the picture, in a PNG).
class ViewCanvas {
 public:
  ViewCanvas(const render::ViewResult& view, double width_pt);
  Figure& figure() { return figure_; }
  double px_per_pt() const { return px_per_pt_; }
  // The labels' base style: 7.2 pt, light grey on the dark picture, centred vertically.
  static TextStyle text_style();
  // A dark plate under a label, readable over land, cloud and bright shells [pt].
  void plate(double x, double y, double w, double h, double alpha);
  // A band across the top with `title` (plain text, escaped here; shrunk to fit rather than cut
  // at the edges); returns the band's height, 0 for an empty title [pt].
  double title_band(const std::string& title);
  // A note in small print at the bottom, aligned `align` at x [pt]: on two lines (split at its
  // first "; ") when wider than `max_width_pt`.
  void bottom_note(double x, const std::string& text, Align align, double max_width_pt);
  LabelledView finish();

 private:
  Figure figure_;
  double px_per_pt_;
};

// A name cut to `max_chars` characters (UTF-8) with an ellipsis, for a legend on the picture:
// the briefing's tables and the JSON keep it whole.
std::string shortened_name(const std::string& name, std::size_t max_chars);

}  // namespace apsis::report
