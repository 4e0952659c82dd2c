// report/plot/encounter_labels.h: the encounter close-up (render/views/encounter_view.h) with
// its text: the legend (each object's ellipsoids, the vectors, the hard-body sphere), the
// view's labels (R, T, N at the axis tips, the scale bar's length, the model scale) and an
// optional title, drawn with report/plot/view_labels.h as the orbits view's are.
#pragma once
#include <string>
#include <vector>

#include "render/views/view.h"
#include "report/plot/figure.h"
#include "report/plot/view_labels.h"

namespace apsis::report {

struct EncounterLabels {
  std::string title;                         // plain text; "" draws none
  std::string primary_name, secondary_name;  // plain text, as in the CDM
  // The close-up (ellipsoids in the RTN frame) or the RIC view (relative track and tube).
  enum class Kind { encounter, ric } kind = Kind::encounter;
};

// The RIC view's 3-sigma region as the legend and the briefing's caption name it: "combined 3σ
// tube", or the ellipsoids it drew instead and their spacing (render::ViewResult's
// ric_ellipsoid_step_s, in s; 0: the tube).
std::string ric_region_text(double ellipsoid_step_s);

// The canvas is `width_pt` wide (text sizes in its points, as label_orbits_view).
LabelledView label_encounter_view(const render::ViewResult& view, const EncounterLabels& labels,
                                  double width_pt = 250);

}  // namespace apsis::report
