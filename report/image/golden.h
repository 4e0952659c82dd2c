// report/image/golden.h: golden-image comparison (ARCHITECTURE.md "Golden images").
#pragma once
#include <string>

#include "render/image/rgb_image.h"

namespace apsis::report {

struct GoldenTolerance {
  int max_channel_delta = 3;    // a pixel differs when a channel moves by more [/255]
  double max_fraction = 0.001;  // fail when more than this fraction of pixels differ
  std::string reason;           // why a sidecar loosened it
};

// Default tolerances: GL scenes and PDF rasters 3/255 and 0.1 %; Cairo plots 1/255, 0.05 %.
GoldenTolerance scene_tolerance();
GoldenTolerance plot_tolerance();

struct GoldenResult {
  bool passed = false;
  bool exact = false;
  bool missing = false;           // no golden on disk (always a failure)
  bool updated = false;           // APSIS_UPDATE_GOLDEN=1 rewrote it
  double differing_fraction = 0;  // pixels over the channel delta / all pixels
  int max_delta = 0;
  double rms = 0;       // over all channels [/255]
  std::string message;  // what happened, with artefact paths
};

// Compares `actual` with golden/<suite>/<name>.png. A <name>.json beside the golden overrides
// the tolerance ({"max_channel_delta": 3, "max_fraction": 0.001, "reason": "..."}). On failure
// writes <artefact_dir>/<suite>/<name>.{actual,expected,diff}.png and <name>.json (metrics,
// tolerance, GL fingerprint) and names them in the message. APSIS_UPDATE_GOLDEN=1 rewrites the
// golden instead (refused when CI is set).
GoldenResult compare_with_golden(const render::RgbImage& actual, const std::string& golden_root,
                                 const std::string& suite, const std::string& name,
                                 const GoldenTolerance& tolerance, const std::string& artefact_dir,
                                 const std::string& fingerprint = "");

}  // namespace apsis::report
