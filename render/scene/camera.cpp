#include "render/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {
// The points' box on the picture plane in tangent units (x right, y up, over the depth) for an
// eye at `eye` looking along f with right s and up u; false when a point is not in front.
struct TangentBox {
  double x0, x1, y0, y1;
};
bool tangent_box(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& eye,
                 const Eigen::Vector3d& f, const Eigen::Vector3d& s, const Eigen::Vector3d& u,
                 TangentBox& box) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  box = {kInf, -kInf, kInf, -kInf};
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d q = p - eye;
    const double z = q.dot(f);
    if (!(z > 1e-9)) return false;
    const double x = q.dot(s) / z, y = q.dot(u) / z;
    box = {std::min(box.x0, x), std::max(box.x1, x), std::min(box.y0, y), std::max(box.y1, y)};
  }
  return true;
}
}  // namespace

void frame_points(Camera& cam, const std::vector<Eigen::Vector3d>& pts, double fill) {
  if (pts.empty()) return;
  const Eigen::Vector3d f = (cam.target - cam.eye).normalized();
  const Eigen::Vector3d s = f.cross(cam.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  const double ty = std::tan(0.5 * cam.fov_y_rad) * fill, tx = ty * cam.aspect;
  // For an eye distance d from the target along -f: centre the box by moving the target across
  // (a few fixed-point steps: a shift of the eye moves each point by shift/depth), then return
  // how much of the allowed frame the box takes (> 1: does not fit).
  Eigen::Vector3d target = cam.target;
  const auto extent_at = [&](double d) {
    TangentBox b{};
    for (int k = 0; k < 6; ++k) {
      if (!tangent_box(pts, target - d * f, f, s, u, b))
        return std::numeric_limits<double>::infinity();
      target += d * (0.5 * (b.x0 + b.x1) * s + 0.5 * (b.y0 + b.y1) * u);
    }
    if (!tangent_box(pts, target - d * f, f, s, u, b))
      return std::numeric_limits<double>::infinity();
    return std::max((b.x1 - b.x0) / (2 * tx), (b.y1 - b.y0) / (2 * ty));
  };
  // The extent falls as the eye backs off: bisect (in log d) for the distance where it is 1,
  // from a distance that fits outward and one that does not inward.
  double hi = std::max((cam.target - cam.eye).norm(), 1e-6);
  for (int k = 0; k < 60 && extent_at(hi) > 1; ++k) hi *= 2;
  double lo = hi;
  for (int k = 0; k < 60 && extent_at(lo) <= 1; ++k) lo *= 0.5;
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    (extent_at(mid) > 1 ? lo : hi) = mid;
  }
  extent_at(hi);  // leaves `target` centred for the distance that fits
  cam.target = target;
  cam.eye = target - hi * f;
  double z0 = std::numeric_limits<double>::infinity(), z1 = 0;
  for (const Eigen::Vector3d& p : pts) {
    const double z = (p - cam.eye).dot(f);
    z0 = std::min(z0, z);
    z1 = std::max(z1, z);
  }
  cam.near_plane = std::max(1e-3, 0.8 * z0);
  cam.far_plane = 1.25 * z1 + 1e-3;
}

}  // namespace apsis::render
