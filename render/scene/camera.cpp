#include "render/scene/camera.h"

#include <cmath>

namespace apsis::render {

Mat4 Camera::view() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Mat4 Camera::projection() const {
  const double t = 1.0 / std::tan(0.5 * fov_y_rad);
  Mat4 m = Mat4::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2.0 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Vector2d Camera::to_pixels(const Eigen::Vector3d& p, int width, int height) const {
  const Eigen::Vector4d c = view_projection() * p.homogeneous();
  const double x = c.x() / c.w(), y = c.y() / c.w();
  return {(x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height};
}

}  // namespace apsis::render
