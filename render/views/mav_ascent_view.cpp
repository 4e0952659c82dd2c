#include "render/views/mav_ascent_view.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "render/context/framebuffer.h"
#include "render/context/gl_context.h"
#include "render/scene/background.h"
#include "render/scene/camera.h"
#include "render/scene/flat_batch.h"
#include "render/scene/shader.h"
#include "render/scene/sphere_mesh.h"

namespace apsis::render {

namespace {

using Eigen::Vector3d;

const char* kMarsVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 uv;
uniform mat4 mvp;
out vec3 v_normal;
void main() {
  v_normal = position;
  gl_Position = mvp * vec4(position, 1.0);
})";

// A butterscotch globe lit from the camera's upper left, a graticule every 15 deg (darker every
// 45 deg; every 1 deg when `fine`, for close-ups) computed per fragment so it stays one pixel
// wide at any zoom, and a thin warm limb. No surface features: none ships with Debian, and
// invented ones would read as data.
const char* kMarsFragment = R"(#version 330 core
in vec3 v_normal;
uniform vec3 sun;
uniform vec3 eye;
uniform vec3 pole;
uniform vec3 meridian;
uniform float step_deg;
out vec4 frag;
const float PI = 3.14159265358979;
float grid_line(float angle_deg, float step_deg) {
  float f = angle_deg / step_deg;
  float d = abs(f - floor(f + 0.5));
  float w = fwidth(f);
  return 1.0 - smoothstep(0.5 * w, 1.5 * w, d);
}
void main() {
  vec3 n = normalize(v_normal);
  vec3 east0 = normalize(cross(pole, meridian));
  float lat = degrees(asin(clamp(dot(n, pole), -1.0, 1.0)));
  float lon = degrees(atan(dot(n, east0), dot(n, meridian)));
  vec3 base = vec3(0.74, 0.46, 0.30);
  float g = max(0.55 * grid_line(lat, step_deg), 0.55 * grid_line(lon, step_deg));
  g = max(g, 0.9 * max(grid_line(lat, 3.0 * step_deg), grid_line(lon, 3.0 * step_deg)));
  base = mix(base, vec3(0.36, 0.20, 0.12), 0.45 * g);
  float diffuse = max(dot(n, sun), 0.0);
  vec3 color = base * (0.22 + 0.85 * diffuse);
  float facing = max(dot(n, normalize(eye - n)), 0.0);
  color += pow(1.0 - facing, 3.0) * vec3(0.55, 0.30, 0.18) * (0.3 + 0.7 * diffuse);
  frag = vec4(color, 1.0);
})";

Rgba rgba(const float c[3], float a) { return {c[0], c[1], c[2], a}; }

// Adds a track as one polyline a phase (so each phase has its colour).
void add_track(FlatBatch& batch, const AscentTrack& t, double scale, double width, float alpha) {
  size_t i = 0;
  while (i + 1 < t.r.size()) {
    const int phase = t.phase.empty() ? 0 : t.phase[i];
    std::vector<Vector3d> pts{t.r[i] * scale};
    size_t j = i + 1;
    for (; j < t.r.size(); ++j) {
      pts.push_back(t.r[j] * scale);
      if (!t.phase.empty() && t.phase[j] != phase) break;
    }
    const float* c = t.failed     ? kFailedColor
                     : phase == 0 ? kBurn1Color
                     : phase == 1 ? kCoastColor
                                  : kBurn2Color;
    batch.polyline(pts, width, rgba(c, alpha));
    i = j;
  }
}

}  // namespace

ViewResult render_mav_ascent_view(const MavAscentViewInput& in, const ViewOptions& opt) {
  return render_mav_ascent_view(thread_offscreen_context(gl_backend_from_environment()), in, opt);
}

ViewResult render_mav_ascent_view(GlContext& ctx, const MavAscentViewInput& in,
                                  const ViewOptions& opt) {
  ViewResult out;
  ctx.make_current();
  out.fingerprint = ctx.fingerprint();
  Framebuffer& fb = framebuffer(ctx, opt.width, opt.height, 4);
  fb.bind();
  glDisable(GL_DITHER);

  // Scene units are Mars radii.
  const double scale = 1.0 / in.planet_radius;
  const Vector3d site =
      in.launch_site.norm() > 0 ? Vector3d(in.launch_site * scale) : Vector3d(1, 0, 0);

  // Frame the nominal ascent (or the whole fan when there is no nominal) and the launch site;
  // for burn 1 only the burn-1 points of every track.
  const bool burn1 = in.framing == MavAscentViewInput::Framing::burn1;
  std::vector<Vector3d> framed = {site};
  const auto take = [&](const AscentTrack& t) {
    for (size_t i = 0; i < t.r.size(); ++i) {
      if (!burn1 || t.phase.empty() || t.phase[i] == 0) framed.push_back(t.r[i] * scale);
    }
  };
  if (!in.nominal.r.empty() && !burn1) {
    take(in.nominal);
  } else {
    take(in.nominal);
    for (const AscentTrack& t : in.tracks) take(t);
  }
  Vector3d lo = site, hi = site;
  for (const Vector3d& p : framed) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vector3d center = 0.5 * (lo + hi);
  double radius = burn1 ? 0.005 : 0.3;
  for (const Vector3d& p : framed) radius = std::max(radius, (p - center).norm());

  // The flight plane's normal, from the nominal's first and last points.
  Vector3d plane_normal = in.spin_axis;
  if (in.nominal.r.size() > 2) {
    const Vector3d n = in.nominal.r.front().cross(in.nominal.r.back());
    if (n.norm() > 1e-6 * in.nominal.r.front().squaredNorm()) plane_normal = n.normalized();
  }
  const Vector3d out_dir = center.norm() > 1e-6 ? center.normalized() : Vector3d(site.normalized());
  // Whole ascent: from the side of the flight plane, a little above it, so the arc's height
  // over the limb reads as altitude. Burn 1: from above and to the side of the pad, looking
  // down the climb.
  const Vector3d downrange = plane_normal.cross(out_dir).normalized();
  const Vector3d dir = burn1 ? (0.55 * out_dir + 0.65 * plane_normal - 0.5 * downrange).normalized()
                             : (0.25 * out_dir + 0.97 * plane_normal).normalized();
  Camera cam;
  cam.fov_y_rad = 30.0 * 3.14159265358979 / 180.0;
  cam.aspect = static_cast<double>(opt.width) / opt.height;
  const double half_fov =
      0.5 * std::min(cam.fov_y_rad, 2 * std::atan(std::tan(0.5 * cam.fov_y_rad) * cam.aspect));
  const double distance = radius / std::sin(half_fov) * 1.10;
  cam.target = center;
  cam.eye = center + distance * dir;
  Vector3d up = out_dir - out_dir.dot(dir) * dir;
  cam.up = up.norm() > 1e-3 ? up.normalized() : in.spin_axis;
  cam.near_plane = std::max(1e-4, distance - 3.0);
  cam.far_plane = distance + 3.0;

  const ShaderProgram& flat = flat_program(ctx);
  draw_background_gradient(flat);

  {
    const ShaderProgram& mars = ctx.resource<ShaderProgram>(
        "program:mars", [] { return std::make_unique<ShaderProgram>(kMarsVertex, kMarsFragment); });
    SphereMesh sphere(burn1 ? 720 : 192, burn1 ? 360 : 96);
    const Eigen::Matrix4f mvp = cam.view_projection().cast<float>();
    // Light from behind the camera's left shoulder and above, so the arc's ground track is lit.
    const Vector3d right = dir.cross(cam.up).normalized();
    const Eigen::Vector3f sun =
        (0.75 * dir - 0.45 * right + 0.5 * cam.up).normalized().cast<float>();
    const Eigen::Vector3f eye = cam.eye.cast<float>();
    const Eigen::Vector3f pole = in.spin_axis.normalized().cast<float>();
    Vector3d meridian = site - site.dot(in.spin_axis.normalized()) * in.spin_axis.normalized();
    if (meridian.norm() < 1e-6) meridian = Vector3d::UnitX();
    const Eigen::Vector3f mer = meridian.normalized().cast<float>();
    mars.use();
    glUniformMatrix4fv(mars.uniform("mvp"), 1, GL_FALSE, mvp.data());
    glUniform3fv(mars.uniform("sun"), 1, sun.data());
    glUniform3fv(mars.uniform("eye"), 1, eye.data());
    glUniform3fv(mars.uniform("pole"), 1, pole.data());
    glUniform3fv(mars.uniform("meridian"), 1, mer.data());
    glUniform1f(mars.uniform("step_deg"), burn1 ? 1.0f : 15.0f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    sphere.draw();
    glDisable(GL_CULL_FACE);
  }

  const double line_px = std::max(1.0, opt.width / 900.0);
  // Target orbit: thin and faint, hidden part fainter still.
  if (!in.target_orbit.empty()) {
    std::vector<Vector3d> pts;
    for (const Vector3d& p : in.target_orbit) pts.push_back(p * scale);
    FlatBatch target(cam, opt.width, opt.height);
    target.polyline(pts, line_px, {1.0f, 1.0f, 1.0f, 0.18f});
    target.draw(flat, false);
    target.polyline(pts, line_px, {1.0f, 1.0f, 1.0f, 0.55f});
    target.draw(flat, true);
  }
  // The fan: many thin translucent lines so that density shows where most runs went.
  FlatBatch fan(cam, opt.width, opt.height);
  for (const AscentTrack& t : in.tracks)
    add_track(fan, t, scale, 1.3 * line_px, t.failed ? 0.95f : 0.45f);
  fan.draw(flat, true);
  if (!in.nominal.r.empty()) {
    FlatBatch nominal(cam, opt.width, opt.height);
    add_track(nominal, in.nominal, scale, 2.6 * line_px, 1.0f);
    nominal.draw(flat, true);
  }
  FlatBatch marks(cam, opt.width, opt.height);
  const double ring_px = std::max(6.0, opt.width / 110.0);
  marks.disk(site, ring_px * 0.35, {1.0f, 1.0f, 1.0f, 1.0f});
  marks.ring(site, ring_px, std::max(1.5, line_px), {1.0f, 1.0f, 1.0f, 0.95f});
  marks.draw(flat, false);

  const Eigen::Vector2d px = cam.to_pixels(site, opt.width, opt.height);
  out.tca_x = px.x();
  out.tca_y = px.y();
  out.image = fb.read_rgb();
  return out;
}

}  // namespace apsis::render
