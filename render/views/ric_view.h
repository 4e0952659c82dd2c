// render/views/ric_view.h: the "ric" view, for slow and long encounters (GEO, formation
// flying, sub-m/s approaches): the secondary's trajectory relative to the primary over the
// encounter window, in the primary's rotating RIC frame (radial, in-track, cross-track; metres,
// origin at the primary), two-body for both objects, with a 3-sigma tube of the combined
// position covariance at TCA around it (its section normal to the path is the covariance's
// marginal in that plane, so the tube is the envelope of the 3-sigma ellipsoids carried along
// the path; the covariance is not propagated), the hard-body sphere at the origin, the R, I, C
// axes and a scale bar. Where the path turns more sharply than the tube is wide (a relative
// orbit's loop across a kilometres-long in-track sigma) a tube would fold through itself, and
// the view draws the 3-sigma ellipsoid at nine points of the path instead
// (ViewResult::ric_ellipsoid_step_s).
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "compute/propagate/two_body.h"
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

// Which 3-D view tells an encounter's story. The close-up and the 2-D Pc picture the relative
// motion as a straight line through the encounter (inertial, rectilinear); a slow, long
// encounter (formation flying, sub-m/s approaches) curves away from it while the secondary is
// still within a few sigma of the disk, and its picture is the RIC view's curved track. The
// measure: over the time the secondary spends within 3 sigma of reaching the hard-body sphere
// (Coppola's bounds for gamma = erfc(3 / sqrt 2)), the largest Mahalanobis length, in the combined
// position covariance at TCA, of the two-body relative track's departure from the straight
// line r + v t. Inertial, not in the primary's rotating frame: the frame's turn bends every
// track on the picture (CARA's ICESAT-2 vs SPACEBEE-114, 15 km/s with a 136 km in-track sigma,
// bends 1800 sigma in RIC over its 29 s) without changing the encounter. From 0.1 sigma the RIC
// view is chosen: a shift of a tenth of a sigma moves a Pc at Mahalanobis distance 2 by about 20 %
// (exp(2 x 0.1)), which a straight-line picture hides.
inline constexpr double kRicViewBendSigma = 0.1;

struct EncounterShape {
  double tau0_s = 0, tau1_s = 0;  // the bounds measured over, relative to TCA [s]
  double duration_s = 0;          // tau1 - tau0 [s]
  double bend_sigma = 0;          // the largest departure from the straight line [sigma]
  bool ric_view = false;          // bend_sigma >= kRicViewBendSigma
};

// From the states at TCA (inertial) and both position covariances. Unbounded Coppola bounds
// (no relative velocity) are cut to half the shorter orbital period each side.
EncounterShape encounter_shape(const EncounterViewInput& input);

}  // namespace apsis::render
