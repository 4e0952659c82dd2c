// report/plot/orbits_labels.h: the orbits view (render/views/orbits_view.h) with its labels: a
// title, the legend (primary and secondary colours, the TCA marker), the TCA time beside the
// marker and the notes under the picture. One drawing for the briefing's orbits figure and for
// `apsis render`'s PNG. It lives in report, not render: the labels are Pango text on Cairo, the
// report layer's canvas (report/plot/figure.h); render draws with OpenGL alone and links no
// text library, and a render -> report dependency would run the layers backwards.
#pragma once
#include <string>
#include <vector>

#include "compute/time/epoch.h"
#include "render/image/rgb_image.h"
#include "render/views/orbits_view.h"
#include "report/plot/figure.h"

namespace apsis::report {

struct OrbitsLabels {
  std::string title;                         // plain text (escaped here); "" draws none
  std::string primary_name, secondary_name;  // plain text, as in the CDM
  compute::Epoch tca;
};

struct LabelledOrbits {
  render::RgbImage image;  // the view's size in pixels
  double width_pt = 0, height_pt = 0;
  std::vector<DrawnText> texts;  // every label, for layout checks
};

// Draws the labels over the view, on a canvas `width_pt` wide (text sizes are in points of it:
// the briefing lays the figure out 250 pt wide, so the labels have the same size on the page
// and, relative to the picture, in a PNG).
LabelledOrbits label_orbits_view(const render::ViewResult& view, const OrbitsLabels& labels,
                                 double width_pt = 250);

}  // namespace apsis::report
