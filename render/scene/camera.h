// render/scene/camera.h: a perspective camera (right-handed, looking down -z in eye space).
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace apsis::render {

using Mat4 = Eigen::Matrix4d;

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 1);    // position [scene units]
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // look-at point
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_rad = 0.56;  // vertical field of view [rad]
  double aspect = 4.0 / 3.0;
  double near_plane = 0.01, far_plane = 100.0;

  Mat4 view() const;
  Mat4 projection() const;
  Mat4 view_projection() const { return projection() * view(); }
  // Pixel coordinates (origin top left) of a scene point for an image of width x height.
  Eigen::Vector2d to_pixels(const Eigen::Vector3d& p, int width, int height) const;
};

// Moves the camera across and along its viewing direction (direction and up kept) so that the
// points' picture is centred and spans `fill` (0..1) of the frame's width or height, whichever
// binds: a tight frame for any shape, where a bounding sphere leaves an elongated orbit (HEO)
// a band of empty sky. Sets the near and far planes around the points' depths.
void frame_points(Camera& camera, const std::vector<Eigen::Vector3d>& points, double fill);

}  // namespace apsis::render
