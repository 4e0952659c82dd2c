// render/scene/camera.h: a perspective camera (right-handed, looking down -z in eye space).
#pragma once
#include <Eigen/Dense>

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

}  // namespace apsis::render
