#include "render/views/orbits_view.h"

#include <cmath>
#include <limits>
#include <memory>

#include "compute/core/constants.h"
#include "compute/frames/earth_rotation.h"
#include "compute/frames/sun.h"
#include "render/assets/texture.h"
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

std::vector<Vector3d> orbit_points(const compute::CartesianState& s, double scale) {
  // One revolution centred on TCA; hyperbolic states get +/- 2 hours.
  double period = compute::orbital_period(s);
  if (!std::isfinite(period)) period = 4 * 3600.0;
  const int n = 720;
  std::vector<Vector3d> pts;
  pts.reserve(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double dt = period * (static_cast<double>(k) / n - 0.5);
    pts.push_back(compute::propagate_two_body(s, dt).r * scale);
  }
  return pts;
}

Rgba rgba(const float c[3], float a) { return {c[0], c[1], c[2], a}; }

const Mesh& earth_sphere(GlContext& ctx) {
  return ctx.resource<Mesh>("sphere:160x80",
                            [] { return std::make_unique<Mesh>(make_sphere(160, 80)); });
}

struct EarthMaps {
  const Texture2D* day = nullptr;    // null: not found, the Earth is a plain sphere
  const Texture2D* night = nullptr;  // null: not found, the night side is dim
};

// The Earth's day and night maps with their mipmaps, once per context (and file): a briefing
// draws several views with one context, a nightly worker many briefings. Warnings go to
// `warnings` when it is given.
EarthMaps earth_maps(GlContext& ctx, std::vector<std::string>* warnings) {
  EarthMaps maps;
  if (const auto path = find_earth_texture()) {
    maps.day = &ctx.resource<Texture2D>(
        "earth-day:" + *path, [&] { return std::make_unique<Texture2D>(read_jpeg(*path)); });
  } else if (warnings) {
    warnings->push_back(
        "Earth texture not found (install xplanet-images or set APSIS_EARTH_TEXTURE): the "
        "Earth is drawn as a plain sphere");
  }
  if (maps.day) {
    if (const auto path = find_earth_night_texture()) {
      maps.night = &ctx.resource<Texture2D>(
          "earth-night:" + *path, [&] { return std::make_unique<Texture2D>(read_jpeg(*path)); });
    } else if (warnings) {
      warnings->push_back(
          "Earth night texture not found (xplanet-images' night.jpg or "
          "APSIS_EARTH_NIGHT_TEXTURE): the night side is drawn dim");
    }
  }
  return maps;
}

}  // namespace

OrbitsViewInput orbits_input(const compute::Conjunction& c) {
  return {c.tca, {c.primary.r_eci, c.primary.v_eci}, {c.secondary.r_eci, c.secondary.v_eci}};
}

void prepare_orbits_view(GlContext& ctx) {
  ctx.make_current();
  flat_program(ctx);
  lit_program(ctx);
  earth_sphere(ctx);
  earth_maps(ctx, nullptr);
}

ViewResult render_orbits_view(const OrbitsViewInput& in, const ViewOptions& opt) {
  return render_orbits_view(thread_offscreen_context(gl_backend_from_environment()), in, opt);
}

ViewResult render_orbits_view(GlContext& ctx, const OrbitsViewInput& in, const ViewOptions& opt) {
  ViewResult out;
  ctx.make_current();
  out.fingerprint = ctx.fingerprint();
  Framebuffer& fb = framebuffer(ctx, opt.width, opt.height, 4);
  fb.bind();
  glDisable(GL_DITHER);  // so that a driver which honours dithering cannot shift pixels

  // Scene units are Earth radii (float-friendly).
  const double scale = 1.0 / compute::kEarthRadius;
  const std::vector<Vector3d> o1 = orbit_points(in.primary, scale);
  const std::vector<Vector3d> o2 = orbit_points(in.secondary, scale);
  const Vector3d tca = in.primary.r * scale;

  // Camera: from the TCA side, tilted towards the primary's orbit normal, framing both orbits
  // and the Earth (LEO to GEO, and HEO's long ellipses) tightly: the points' picture fills 92 %
  // of the frame's width or height (a margin for the line width and the TCA ring).
  const Vector3d r_hat = in.primary.r.normalized();
  const Vector3d n_hat = in.primary.r.cross(in.primary.v).normalized();
  const Vector3d t_hat = n_hat.cross(r_hat);
  const Vector3d dir = (0.78 * r_hat + 0.52 * n_hat + 0.34 * t_hat).normalized();
  Camera cam;
  cam.fov_y_rad = 32.0 * compute::kPi / 180.0;
  cam.aspect = static_cast<double>(opt.width) / opt.height;
  cam.target = Vector3d::Zero();
  cam.eye = 10.0 * dir;  // a start: frame_points sets the distance
  Vector3d up = Vector3d::UnitZ() - Vector3d::UnitZ().dot(dir) * dir;
  cam.up = up.norm() > 1e-3 ? up.normalized() : n_hat;
  {
    std::vector<Vector3d> framed = o1;
    framed.insert(framed.end(), o2.begin(), o2.end());
    // The Earth: a Fibonacci lattice on the unit sphere (1500 points, 0.09 radii apart, so its
    // extent in any direction is within 1 - cos(0.05) ~ 0.002 radii of the sphere's).
    constexpr int kEarthPoints = 1500;
    for (int k = 0; k < kEarthPoints; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / kEarthPoints, rho = std::sqrt(1.0 - z * z);
      const double lon = k * 2.39996322972865332;  // the golden angle [rad]
      framed.emplace_back(rho * std::cos(lon), rho * std::sin(lon), z);
    }
    frame_points(cam, framed, 0.92);
  }

  const ShaderProgram& flat = flat_program(ctx);

  draw_background_gradient(flat);

  // The Earth, rotated to TCA (GMST) and lit by the Sun of TCA.
  {
    const Mesh& sphere = earth_sphere(ctx);
    const EarthMaps maps = earth_maps(ctx, &out.warnings);
    const Texture2D* tex = maps.day;
    const Texture2D* night = maps.night;
    // Day side lit by the Sun, the night side with its city lights (xplanet's night map)
    // through a twilight band about 6 degrees wide each side of the terminator (cos 84 deg =
    // 0.1), and a thin blue limb, brighter on the day side, so that the globe reads as a
    // sphere against the dark background. No highlight: the maps already hold the oceans'.
    Material earth;
    earth.color = {0.20f, 0.33f, 0.52f};  // a plain ocean blue without the map
    earth.texture = tex;
    earth.night_texture = night;
    earth.ambient = 0.16f;
    earth.diffuse = 0.92f;
    earth.specular = 0.0f;
    earth.twilight = 0.1f;
    earth.rim = 1.0f;
    earth.rim_power = 3.0f;
    earth.rim_lit = 0.65f;
    earth.rim_color = {0.22f, 0.42f, 0.85f};
    Mat4 model = Mat4::Identity();
    model.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(compute::gmst_rad(in.tca), Vector3d::UnitZ()).toRotationMatrix();
    Scene scene;
    scene.add({&sphere, model, earth});
    scene.draw(lit_program(ctx), cam, compute::sun_direction_eci(in.tca));
  }

  // Orbits: the part hidden by the Earth faint, the visible part solid.
  const double line_px = std::max(1.5, opt.width / 340.0);
  FlatBatch lines(cam, opt.width, opt.height);
  lines.polyline(o1, line_px, rgba(kPrimaryColor, 0.28f));
  lines.polyline(o2, line_px, rgba(kSecondaryColor, 0.28f));
  lines.draw(flat, false);
  lines.polyline(o1, line_px, rgba(kPrimaryColor, 1.0f));
  lines.polyline(o2, line_px, rgba(kSecondaryColor, 1.0f));
  lines.draw(flat, true);

  // TCA: both objects' dots and a white ring, always on top.
  FlatBatch marks(cam, opt.width, opt.height);
  const double ring_px = std::max(6.0, opt.width / 90.0);
  marks.disk(tca, ring_px * 0.42, rgba(kPrimaryColor, 1.0f));
  marks.disk(in.secondary.r * scale, ring_px * 0.25, rgba(kSecondaryColor, 1.0f));
  marks.ring(tca, ring_px, std::max(1.5, line_px * 0.8), {1.0f, 1.0f, 1.0f, 0.95f});
  marks.draw(flat, false);

  // Coincident orbits: every point of the primary's within 2 line widths of the secondary's
  // polyline on the picture (both sampled at 720 points a revolution: nearest vertex is enough).
  {
    std::vector<Eigen::Vector2d> p2;
    p2.reserve(o2.size());
    for (const Vector3d& p : o2) p2.push_back(cam.to_pixels(p, opt.width, opt.height));
    double worst = 0;
    for (size_t i = 0; i < o1.size() && worst <= 2 * line_px; i += 4) {
      const Eigen::Vector2d q = cam.to_pixels(o1[i], opt.width, opt.height);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& r : p2) best = std::min(best, (r - q).squaredNorm());
      worst = std::max(worst, std::sqrt(best));
    }
    out.orbits_coincide = worst <= 2 * line_px;
  }
  const Eigen::Vector2d px = cam.to_pixels(tca, opt.width, opt.height);
  out.tca_x = px.x();
  out.tca_y = px.y();
  out.image = fb.read_rgb();
  return out;
}

}  // namespace apsis::render
