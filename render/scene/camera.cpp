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
// The points in the camera's axes about its first target: depth along f and offsets along the
// right s and up u [scene units]. Moving the eye back along -f by d adds d to every depth, and
// moving the target across changes only the offsets, so the search below reads three numbers a
// point instead of redoing 3-vector arithmetic. For 2,942 points (as many as the orbits view
// frames: two orbits and the Earth) a call took 3.2 ms instead of 6.0 (g++ -O3) and 34 ms
// instead of 546 in the sanitizer build, where Eigen's small-vector calls are not inlined away,
// and gave the same camera to 3e-15.
struct CameraAxesPoints {
  std::vector<double> depth, right, up;
};
// The points' box on the picture plane in tangent units (x right, y up, over the depth) for the
// eye d behind the target along -f, with the target moved across by (shift_s, shift_u); false
// when a point is not in front.
struct TangentBox {
  double x0, x1, y0, y1;
};
bool tangent_box(const CameraAxesPoints& pts, double d, double shift_s, double shift_u,
                 TangentBox& box) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  box = {kInf, -kInf, kInf, -kInf};
  const size_t n = pts.depth.size();
  for (size_t i = 0; i < n; ++i) {
    const double z = pts.depth[i] + d;
    if (!(z > 1e-9)) return false;
    const double x = (pts.right[i] - shift_s) / z, y = (pts.up[i] - shift_u) / z;
    box.x0 = std::min(box.x0, x);
    box.x1 = std::max(box.x1, x);
    box.y0 = std::min(box.y0, y);
    box.y1 = std::max(box.y1, y);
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
  CameraAxesPoints axes;
  axes.depth.reserve(pts.size());
  axes.right.reserve(pts.size());
  axes.up.reserve(pts.size());
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d q = p - cam.target;
    axes.depth.push_back(q.dot(f));
    axes.right.push_back(q.dot(s));
    axes.up.push_back(q.dot(u));
  }
  // For an eye distance d from the target along -f: centre the box by moving the target across
  // (a few fixed-point steps: a shift of the eye moves each point by shift/depth), then return
  // how much of the allowed frame the box takes (> 1: does not fit).
  double shift_s = 0, shift_u = 0;  // the target's move across [scene units]
  const auto extent_at = [&](double d) {
    TangentBox b{};
    for (int k = 0; k < 6; ++k) {
      if (!tangent_box(axes, d, shift_s, shift_u, b))
        return std::numeric_limits<double>::infinity();
      shift_s += d * 0.5 * (b.x0 + b.x1);
      shift_u += d * 0.5 * (b.y0 + b.y1);
    }
    if (!tangent_box(axes, d, shift_s, shift_u, b)) return std::numeric_limits<double>::infinity();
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
  extent_at(hi);  // leaves the target centred for the distance that fits
  cam.target += shift_s * s + shift_u * u;
  cam.eye = cam.target - hi * f;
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
