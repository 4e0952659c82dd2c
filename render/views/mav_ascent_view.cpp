#include "render/views/mav_ascent_view.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "render/context/framebuffer.h"
#include "render/context/gl_context.h"
#include "render/scene/background.h"
#include "render/scene/camera.h"
#include "render/scene/flat_batch.h"
#include "render/scene/lit_program.h"
#include "render/scene/mesh.h"

namespace apsis::render {

namespace {

using Eigen::Vector3d;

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
    const int slices = burn1 ? 720 : 192, stacks = burn1 ? 360 : 96;
    const Mesh& sphere =
        ctx.resource<Mesh>("sphere:" + std::to_string(slices) + "x" + std::to_string(stacks),
                           [&] { return std::make_unique<Mesh>(make_sphere(slices, stacks)); });
    // Light from behind the camera's left shoulder and above, so the arc's ground track is lit.
    const Vector3d right = dir.cross(cam.up).normalized();
    const Vector3d sun = (0.75 * dir - 0.45 * right + 0.5 * cam.up).normalized();
    // The globe's own axes: z the spin axis, x the launch site's meridian (the graticule's).
    const Vector3d pole = in.spin_axis.normalized();
    Vector3d meridian = site - site.dot(pole) * pole;
    if (meridian.norm() < 1e-6) meridian = Vector3d::UnitX();
    meridian.normalize();
    Mat4 model = Mat4::Identity();
    model.block<3, 1>(0, 0) = meridian;
    model.block<3, 1>(0, 1) = pole.cross(meridian).normalized();
    model.block<3, 1>(0, 2) = pole;
    // A butterscotch globe with a graticule every 15 deg (darker every 45 deg; every 1 deg for
    // the burn-1 close-up) and a thin warm limb. No surface features: none ships with Debian,
    // and invented ones would read as data.
    Material mars;
    mars.color = {0.74f, 0.46f, 0.30f};
    mars.ambient = 0.22f;
    mars.diffuse = 0.85f;
    mars.specular = 0.0f;
    mars.rim = 1.0f;
    mars.rim_power = 3.0f;
    mars.rim_lit = 0.7f;
    mars.rim_color = {0.55f, 0.30f, 0.18f};
    mars.graticule_step_deg = burn1 ? 1.0f : 15.0f;
    mars.graticule_color = {0.36f, 0.20f, 0.12f};
    Scene scene;
    scene.add({&sphere, model, mars});
    scene.draw(lit_program(ctx), cam, sun);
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
