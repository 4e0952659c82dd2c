// render/views/orbits_view.h: the "orbits" view: the Earth as a lit, textured sphere, both
// objects' orbits over one revolution around TCA (two-body), both objects marked at TCA.
#pragma once
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/propagate/two_body.h"
#include "compute/time/epoch.h"
#include "render/image/rgb_image.h"

namespace apsis::render {

struct OrbitsViewInput {
  compute::Epoch tca;                          // sets the Earth's rotation and the Sun
  compute::CartesianState primary, secondary;  // inertial states at TCA [m, m/s]
};

OrbitsViewInput orbits_input(const compute::Conjunction& c);

struct ViewOptions {
  int width = 1024, height = 768;  // [px]
};

struct ViewResult {
  RgbImage image;
  std::vector<std::string> warnings;  // e.g. no Earth texture
  double tca_x = 0, tca_y = 0;        // pixel position of the TCA marker (origin top left)
  // The two orbits run within a few line widths of each other over the whole picture (a
  // leader-follower pair, co-located GEO slots): the one drawn last hides the other, and the
  // picture must say so.
  bool orbits_coincide = false;
  std::string fingerprint;  // GL renderer and version
};

// Colours of the two objects in every picture apsis draws (Okabe-Ito sky blue and orange,
// distinguishable with the common colour-vision deficiencies), 0..1 RGB.
inline constexpr float kPrimaryColor[3] = {0.337f, 0.706f, 0.914f};
inline constexpr float kSecondaryColor[3] = {0.902f, 0.624f, 0.0f};

// Renders off screen; deterministic for the same input on the same machine. Throws
// std::runtime_error when no GL context is available.
ViewResult render_orbits_view(const OrbitsViewInput& input, const ViewOptions& options = {});

}  // namespace apsis::render
