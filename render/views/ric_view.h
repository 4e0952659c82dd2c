// render/views/ric_view.h: the "ric" view, for slow and long encounters (GEO, formation
// flying, sub-m/s approaches): the secondary's trajectory relative to the primary over the
// encounter window, in the primary's rotating RIC frame (radial, in-track, cross-track; metres,
// origin at the primary), two-body for both objects, with a 3-sigma tube of the combined
// position covariance at TCA around it (its section normal to the path is the covariance's
// marginal in that plane, so the tube is the envelope of the 3-sigma ellipsoids carried along
// the path; the covariance is not propagated), the hard-body sphere at the origin, the R, I, C
// axes and a scale bar.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "render/context/gl_context.h"
#include "render/views/encounter_view.h"
#include "render/views/view.h"

namespace apsis::render {

struct RicTrack {
  std::vector<double> t_s;                // time from TCA [s]
  std::vector<Eigen::Vector3d> position;  // secondary minus primary in the primary's RIC [m]
};

// The secondary's relative track over [-window_s, window_s] around TCA, `samples` points.
RicTrack relative_track_ric(const compute::CartesianState& primary,
                            const compute::CartesianState& secondary, double window_s,
                            int samples = 241);

// The encounter window of the view: the time for the relative motion to cover four times the
// combined 3-sigma extent on each side of TCA, between 1 s and half the primary's period [s].
double ric_window_s(const EncounterViewInput& input);

ViewResult render_ric_view(GlContext& context, const EncounterViewInput& input,
                           const ViewOptions& options = {});

}  // namespace apsis::render
