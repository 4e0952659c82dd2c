// report/plot/orbits_labels.h: the orbits view (render/views/orbits_view.h) with its labels: a
// title, the legend (primary and secondary colours, the TCA marker), the TCA time beside the
// marker and the notes under the picture. One drawing for the briefing's orbits figure and for
// `apsis render`'s PNG, with report/plot/view_labels.h.
#pragma once
#include <string>
#include <vector>

#include "compute/time/epoch.h"
#include "render/image/rgb_image.h"
#include "render/views/orbits_view.h"
#include "report/plot/figure.h"
#include "report/plot/view_labels.h"

namespace apsis::report {

struct OrbitsLabels {
  std::string title;                         // plain text (escaped here); "" draws none
  std::string primary_name, secondary_name;  // plain text, as in the CDM
  compute::Epoch tca;
};

// Draws the labels over the view, on a canvas `width_pt` wide (view_labels.h's ViewCanvas).
LabelledView label_orbits_view(const render::ViewResult& view, const OrbitsLabels& labels,
                               double width_pt = 250);

}  // namespace apsis::report
