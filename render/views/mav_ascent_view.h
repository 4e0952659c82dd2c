// render/views/mav_ascent_view.h: the "mav_ascent" view: Mars as a lit sphere with a
// latitude/longitude graticule, a fan of Monte Carlo ascent trajectories (burn 1, coast,
// burn 2 in distinct colours), the nominal ascent drawn on top, the target orbit and the
// launch site. Mars is drawn schematically (no surface imagery ships with Debian); the
// graticule gives scale and orientation.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "render/image/rgb_image.h"
#include "render/views/orbits_view.h"

namespace apsis::render {

struct AscentTrack {
  std::vector<Eigen::Vector3d> r;  // Mars-centred inertial positions [m]
  std::vector<int> phase;          // per point: 0 burn 1, 1 coast, 2 burn 2
  bool failed = false;             // a run that reported a failure status (drawn in red)
};

struct MavAscentViewInput {
  std::vector<AscentTrack> tracks;                        // the fan (dispersed runs)
  AscentTrack nominal;                                    // drawn wider, on top
  std::vector<Eigen::Vector3d> target_orbit;              // one revolution of the target orbit [m]
  Eigen::Vector3d launch_site = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d spin_axis = Eigen::Vector3d::UnitZ();   // Mars' pole in the same frame
  double planet_radius = 3396190.0;                       // [m]
  // What the camera frames: the whole ascent seen from the side of the flight plane (the
  // climb, the coast arc and the circularisation over the limb), or burn 1 alone, close up
  // from above and behind the pad, where the fan spreads most (the lander-fixed azimuth).
  enum class Framing { whole_ascent, burn1 } framing = Framing::whole_ascent;
};

// Phase colours (Okabe-Ito: orange, grey, sky blue; vermillion for failed runs), 0..1 RGB.
inline constexpr float kBurn1Color[3] = {0.902f, 0.624f, 0.0f};
inline constexpr float kCoastColor[3] = {0.80f, 0.80f, 0.80f};
inline constexpr float kBurn2Color[3] = {0.337f, 0.706f, 0.914f};
inline constexpr float kFailedColor[3] = {0.835f, 0.369f, 0.0f};

// Renders off screen; deterministic for the same input on the same machine. Throws
// std::runtime_error when no GL context is available.
ViewResult render_mav_ascent_view(GlContext& context, const MavAscentViewInput& input,
                                  const ViewOptions& options = {});
// The same on this thread's kept context of $APSIS_GL's backend (thread_offscreen_context).
ViewResult render_mav_ascent_view(const MavAscentViewInput& input, const ViewOptions& options = {});

}  // namespace apsis::render
