// render/views/orbits_view.h: the "orbits" view: the Earth as a lit, textured sphere, both
// objects' orbits over one revolution around TCA (two-body), both objects marked at TCA.
#pragma once
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/propagate/two_body.h"
#include "compute/time/epoch.h"
#include "render/context/gl_context.h"
#include "render/views/view.h"

namespace apsis::render {

struct OrbitsViewInput {
  compute::Epoch tca;                          // sets the Earth's rotation and the Sun
  compute::CartesianState primary, secondary;  // inertial states at TCA [m, m/s]
};

OrbitsViewInput orbits_input(const compute::Conjunction& c);

// Renders off screen; deterministic for the same input on the same machine. Throws
// std::runtime_error when no GL context is available.
ViewResult render_orbits_view(GlContext& context, const OrbitsViewInput& input,
                              const ViewOptions& options = {});
// The same on this thread's kept context of $APSIS_GL's backend (thread_offscreen_context).
ViewResult render_orbits_view(const OrbitsViewInput& input, const ViewOptions& options = {});

// Builds on `context` what every orbits view uses, so that the first view costs no more than
// the next: the flat and lit programs, the Earth's sphere and its day and night maps with their
// mipmaps (about 0.2 s of decoding and upload). The programs' JIT-compiled variants are made at
// the first draw.
void prepare_orbits_view(GlContext& context);

}  // namespace apsis::render
