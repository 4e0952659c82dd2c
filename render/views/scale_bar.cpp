#include "render/views/scale_bar.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace apsis::render {

std::string length_label(double m) {
  char buf[48];
  if (m >= 1000) {
    std::snprintf(buf, sizeof buf, "%g km", m / 1000);
  } else {
    std::snprintf(buf, sizeof buf, "%g m", m);
  }
  return buf;
}

double nice_length_at_most(double x) {
  if (!(x > 0)) return 0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (const double f : {5.0, 2.0, 1.0}) {
    if (f * p <= x * (1 + 1e-12)) return f * p;
  }
  return p;
}

double px_per_m_at_target(const Camera& cam, int height_px) {
  return height_px / (2.0 * (cam.target - cam.eye).norm() * std::tan(0.5 * cam.fov_y_rad));
}

ViewLabel add_scale_bar(const Camera& cam, int width_px, int height_px, double line_px,
                        FlatBatch& marks) {
  using Eigen::Vector3d;
  const double px_per_m = px_per_m_at_target(cam, height_px);
  const double bar_m = nice_length_at_most(0.25 * width_px / px_per_m);
  const Vector3d forward = (cam.target - cam.eye).normalized();
  const Vector3d right = forward.cross(cam.up).normalized();
  const Vector3d cam_up = right.cross(forward);
  const Vector3d bar0 = cam.target - (0.5 * width_px - 22) / px_per_m * right -
                        (0.5 * height_px - 18) / px_per_m * cam_up;
  const Vector3d bar1 = bar0 + bar_m * right;
  const Vector3d tick = 5 / px_per_m * cam_up;
  marks.polyline({bar0 + tick, bar0, bar1, bar1 + tick}, line_px, {1.0f, 1.0f, 1.0f, 0.95f});
  const Eigen::Vector2d b0 = cam.to_pixels(bar0, width_px, height_px);
  const Eigen::Vector2d b1 = cam.to_pixels(bar1, width_px, height_px);
  return {length_label(bar_m), 0.5 * (b0.x() + b1.x()), b0.y() - 16, {1, 1, 1}};
}

}  // namespace apsis::render
