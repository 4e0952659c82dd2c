// render/views/view.h: what every 3-D view takes and gives: the image size, the picture, the
// points the report layer labels (text is drawn there, with Cairo and Pango), and the colours
// of the two objects.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "render/image/rgb_image.h"

namespace apsis::render {

struct ViewOptions {
  int width = 1024, height = 768;  // [px]
};

// A place on the picture the report layer writes `text` at (origin top left) [px].
struct ViewLabel {
  std::string text;
  double x = 0, y = 0;
  std::array<float, 3> color{1.0f, 1.0f, 1.0f};  // 0..1 RGB
};

struct ViewResult {
  RgbImage image;
  std::vector<std::string> warnings;  // e.g. no Earth texture
  double tca_x = 0, tca_y = 0;        // pixel position of the TCA marker (origin top left)
  // The two orbits run within a few line widths of each other over the whole picture (a
  // leader-follower pair, co-located GEO slots): the one drawn last hides the other, and the
  // picture must say so.
  bool orbits_coincide = false;
  // The RIC view drew the combined 3-sigma ellipsoid at points of the track this many seconds
  // apart instead of a tube (the track turns more sharply than the tube is wide: a tube there
  // folds through itself); 0 when it drew the tube.
  double ric_ellipsoid_step_s = 0;
  std::string fingerprint;        // GL renderer and version
  std::vector<ViewLabel> labels;  // axis names, the scale bar's length, the model scale
};

// Colours of the two objects in every picture apsis draws (Okabe-Ito sky blue and orange,
// distinguishable with the common colour-vision deficiencies), 0..1 RGB.
inline constexpr float kPrimaryColor[3] = {0.337f, 0.706f, 0.914f};
inline constexpr float kSecondaryColor[3] = {0.902f, 0.624f, 0.0f};

}  // namespace apsis::render
