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

// Which 3-D view tells an encounter's story. The close-up is a snapshot in the primary's RTN
// frame at TCA, with the relative motion a straight line through it, as the 2-D Pc assumes. A
// slow, long encounter (GEO, formation flying, sub-m/s approaches) curves away from that line,
// as the primary sees it, while the secondary is still within a few sigma of the disk: the
// RIC frame turns with the orbit (Coriolis) and the orbits bend the track. The measure: over
// the conjunction's Coppola bounds (the span outside which the secondary cannot reach the
// hard-body sphere, gamma 1e-16), the largest Mahalanobis length, in the combined position
// covariance at TCA, of the relative track's departure in the primary's rotating RIC frame
// (two-body) from its tangent line at TCA. From 0.1 sigma the RIC view is chosen: a shift of a
// tenth of a sigma moves a Pc at Mahalanobis distance 2 by about 20 % (exp(2 x 0.1)), which a
// straight-line picture hides.
inline constexpr double kRicViewBendSigma = 0.1;

struct EncounterShape {
  double tau0_s = 0, tau1_s = 0;  // the bounds measured over, relative to TCA [s]
  double duration_s = 0;          // tau1 - tau0 [s]
  double bend_sigma = 0;          // the largest departure from the tangent line [sigma]
  bool ric_view = false;          // bend_sigma >= kRicViewBendSigma
};

// From the states at TCA (inertial) and both position covariances. Unbounded Coppola bounds
// (no relative velocity) are cut to half the shorter orbital period each side.
EncounterShape encounter_shape(const EncounterViewInput& input);

}  // namespace apsis::render
