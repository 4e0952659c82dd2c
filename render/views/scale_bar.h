// render/views/scale_bar.h: the scale bar of the close-up and the RIC view: a "nice" length
// (1, 2 or 5 times a power of ten metres, at most a quarter of the image's width) at the bottom
// left of the picture, in the plane through the camera's target facing the camera (true at the
// target's depth; a perspective picture has no single scale), with its length as a label.
#pragma once
#include <string>

#include "render/scene/camera.h"
#include "render/scene/flat_batch.h"
#include "render/views/view.h"

namespace apsis::render {

// A "nice" length (1, 2 or 5 times a power of ten) at most `at_most` [any unit]; 0 for 0.
double nice_length_at_most(double at_most);

// A scale bar's length as its label says it: "50 m", "2 km", "0.5 m".
std::string length_label(double metres);

// Pixels per metre in the plane through the camera's target, for an image `height_px` high.
double px_per_m_at_target(const Camera& camera, int height_px);

// Adds the bar (white, `line_px` wide, 22 px from the left and 18 px from the bottom edge) to
// `marks`; returns its label, the length ("500 m", "2 km") 16 px above it.
ViewLabel add_scale_bar(const Camera& camera, int width_px, int height_px, double line_px,
                        FlatBatch& marks);

}  // namespace apsis::render
