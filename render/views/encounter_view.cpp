#include "render/views/encounter_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "compute/frames/rtn.h"
#include "render/assets/model.h"
#include "render/context/framebuffer.h"
#include "render/scene/background.h"
#include "render/scene/camera.h"
#include "render/scene/flat_batch.h"
#include "render/scene/lit_program.h"
#include "render/scene/mesh.h"
#include "render/views/scale_bar.h"

namespace apsis::render {

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
// Okabe-Ito colours for the vectors and axes (0..1 RGB).
constexpr std::array<float, 3> kMissColor{0.94f, 0.94f, 0.96f};
constexpr std::array<float, 3> kRelVelColor{0.0f, 0.620f, 0.451f};  // bluish green
constexpr std::array<float, 3> kAxisR{0.835f, 0.369f, 0.0f};        // vermillion
constexpr std::array<float, 3> kAxisT{0.941f, 0.894f, 0.259f};      // yellow
constexpr std::array<float, 3> kAxisN{0.800f, 0.475f, 0.655f};      // reddish purple

std::array<float, 3> rgb(const float c[3]) { return {c[0], c[1], c[2]}; }
Rgba rgba4(const float c[3]) { return {c[0], c[1], c[2], 1.0f}; }

// Points on the surface of the unit sphere (a Fibonacci lattice), to frame ellipsoids by.
std::vector<Vector3d> sphere_lattice(int n) {
  std::vector<Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, rho = std::sqrt(1.0 - z * z);
    const double lon = k * 2.39996322972865332;  // the golden angle [rad]
    pts.emplace_back(rho * std::cos(lon), rho * std::sin(lon), z);
  }
  return pts;
}

Vector3d apply(const Matrix4d& m, const Vector3d& p) {
  return m.topLeftCorner<3, 3>() * p + m.block<3, 1>(0, 3);
}

const Mesh& cached_mesh(GlContext& ctx, const std::string& key,
                        const std::function<MeshData()>& make) {
  return ctx.resource<Mesh>(key, [&] { return std::make_unique<Mesh>(make()); });
}

// The model transform placing a model (x forward, z up, metres) at `at` with its own frame's
// T forward and R up, enlarged `scale` times.
Matrix4d model_pose(const Matrix3d& own_rtn_in_scene, const Vector3d& at, double scale) {
  Matrix4d m = Matrix4d::Identity();
  // Model axes x, y, z to the object's T, N, R (x cross y = z holds: T x N = R).
  m.block<3, 1>(0, 0) = own_rtn_in_scene.col(1) * scale;
  m.block<3, 1>(0, 1) = own_rtn_in_scene.col(2) * scale;
  m.block<3, 1>(0, 2) = own_rtn_in_scene.col(0) * scale;
  m.block<3, 1>(0, 3) = at;
  return m;
}

}  // namespace

EncounterViewInput encounter_input(const compute::Conjunction& c) {
  EncounterViewInput in;
  in.primary = {c.primary.r_eci, c.primary.v_eci};
  in.secondary = {c.secondary.r_eci, c.secondary.v_eci};
  in.primary_cov = c.primary.cov_eci.topLeftCorner<3, 3>();
  in.secondary_cov = c.secondary.cov_eci.topLeftCorner<3, 3>();
  in.hbr_m = c.hbr_m;
  in.primary_type = c.primary.object_type;
  in.secondary_type = c.secondary.object_type;
  return in;
}

ViewResult render_encounter_view(GlContext& ctx, const EncounterViewInput& in,
                                 const ViewOptions& opt) {
  // Models first: a file assimp cannot read is the user's error, before any GL work.
  const std::string primary_file =
      in.primary_model.empty() ? bundled_model_path(in.primary_type) : in.primary_model;
  const std::string secondary_file =
      in.secondary_model.empty() ? bundled_model_path(in.secondary_type) : in.secondary_model;
  ctx.make_current();
  const auto cached_model = [&](const std::string& file) -> const GpuModel& {
    return ctx.resource<GpuModel>("model:" + file,
                                  [&] { return std::make_unique<GpuModel>(load_model(file)); });
  };
  const GpuModel& primary_model = cached_model(primary_file);
  const GpuModel& secondary_model = cached_model(secondary_file);
  const Mesh& sphere = cached_mesh(ctx, "sphere:128x64", [] { return make_sphere(128, 64); });
  const Mesh& arrow = cached_mesh(ctx, "arrow", [] { return make_arrow(0.02, 0.06, 0.2); });
  const Mesh& disk = cached_mesh(ctx, "disk:128", [] { return make_disk(128); });

  ViewResult out;
  out.fingerprint = ctx.fingerprint();
  Framebuffer& fb = framebuffer(ctx, opt.width, opt.height, 4);
  fb.bind();
  glDisable(GL_DITHER);

  // The scene frame: the primary's RTN axes, metres, origin at the primary.
  const Matrix3d rtn = compute::rtn_to_inertial(in.primary.r, in.primary.v);
  const Matrix3d to_scene = rtn.transpose();
  const Vector3d miss = to_scene * (in.secondary.r - in.primary.r);
  const Vector3d v_rel = to_scene * (in.secondary.v - in.primary.v);
  const Matrix3d cov_p = to_scene * in.primary_cov * rtn;
  const Matrix3d cov_s = to_scene * in.secondary_cov * rtn;
  const Matrix3d secondary_rtn =
      to_scene * compute::rtn_to_inertial(in.secondary.r, in.secondary.v);

  // The encounter frame: e_v along the relative velocity, e_m the miss direction in the plane
  // normal to it, e_w completing it.
  const Vector3d e_v = v_rel.norm() > 0 ? Vector3d(v_rel.normalized()) : Vector3d::UnitY();
  Vector3d e_m = miss - miss.dot(e_v) * e_v;
  if (e_m.norm() < 1e-9 * std::max(1.0, miss.norm())) {
    e_m = e_v.cross(std::fabs(e_v.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitZ());
  }
  e_m.normalize();
  const Vector3d e_w = e_v.cross(e_m);

  const Matrix4d ell_p1 = ellipsoid_model(Vector3d::Zero(), cov_p, 1.0);
  const Matrix4d ell_p3 = ellipsoid_model(Vector3d::Zero(), cov_p, 3.0);
  const Matrix4d ell_s1 = ellipsoid_model(miss, cov_s, 1.0);
  const Matrix4d ell_s3 = ellipsoid_model(miss, cov_s, 3.0);

  // Frame both 3-sigma ellipsoids, both objects and the hard-body sphere.
  std::vector<Vector3d> framed = {Vector3d::Zero(), miss};
  for (const Vector3d& u : sphere_lattice(400)) {
    framed.push_back(apply(ell_p3, u));
    framed.push_back(apply(ell_s3, u));
    framed.push_back(in.hbr_m * u);
  }
  Vector3d lo = framed.front(), hi = framed.front();
  for (const Vector3d& p : framed) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = std::max((hi - lo).norm(), 1.0);  // the scene's size [m]

  // Oblique to the encounter plane (face on, the picture would repeat the encounter-plane
  // plot): from the side of the miss, a little along the relative velocity.
  Camera cam;
  cam.fov_y_rad = 30.0 * kPi / 180.0;
  cam.aspect = static_cast<double>(opt.width) / opt.height;
  const Vector3d dir = (0.70 * e_w - 0.45 * e_v + 0.40 * e_m).normalized();
  const Vector3d centre = 0.5 * (lo + hi);
  cam.target = centre;
  cam.eye = centre + 3.0 * extent * dir;
  Vector3d up = Vector3d::UnitX() - Vector3d::UnitX().dot(dir) * dir;  // radial up
  if (up.norm() < 0.2) up = e_m - e_m.dot(dir) * dir;
  cam.up = up.normalized();
  frame_points(cam, framed, 0.84);

  const ShaderProgram& flat = flat_program(ctx);
  draw_background_gradient(flat);

  // Light from over the camera's left shoulder.
  const Vector3d forward = (cam.target - cam.eye).normalized();
  const Vector3d right = forward.cross(cam.up).normalized();
  const Vector3d light = (-0.7 * forward + 0.5 * cam.up - 0.45 * right).normalized();

  Scene scene;
  const auto shell = [&](const Matrix4d& m, const float c[3], float opacity, float rim, int group,
                         double k) {
    Material mat;
    mat.color = rgb(c);
    mat.opacity = opacity;
    mat.rim = rim;
    mat.specular = 0.15f;
    scene.add({&sphere, m, mat, group, k});
  };
  shell(ell_p3, kPrimaryColor, 0.13f, 0.9f, 0, 3);
  shell(ell_p1, kPrimaryColor, 0.40f, 0.5f, 0, 1);
  shell(ell_s3, kSecondaryColor, 0.13f, 0.9f, 1, 3);
  shell(ell_s1, kSecondaryColor, 0.40f, 0.5f, 1, 1);
  if (in.hbr_m > 0) {
    Material hbr;
    hbr.color = {0.95f, 0.95f, 0.97f};
    hbr.opacity = 0.45f;
    hbr.rim = 0.6f;
    Matrix4d m = Matrix4d::Identity();
    m.topLeftCorner<3, 3>() *= in.hbr_m;
    scene.add({&sphere, m, hbr, 2, in.hbr_m});
  }
  {
    Material plane;
    plane.color = {0.75f, 0.80f, 0.90f};
    plane.opacity = 0.09f;
    plane.two_sided = true;
    plane.diffuse = 0.2f;
    plane.ambient = 0.8f;
    plane.specular = 0;
    const double r = 0.32 * extent;
    Matrix4d m = Matrix4d::Identity();
    m.block<3, 1>(0, 0) = e_m * r;
    m.block<3, 1>(0, 1) = e_w * r;
    m.block<3, 1>(0, 2) = e_v;
    scene.add({&disk, m, plane, 3, r});
  }

  // Arrows: a shaft 0.4 % of the scene across whatever their length.
  const double arrow_radius = 0.2 * extent;
  const auto add_arrow = [&](const Vector3d& from, const Vector3d& to,
                             const std::array<float, 3>& color) {
    Material mat;
    mat.color = color;
    mat.ambient = 0.45f;
    const double len = (to - from).norm();
    if (len <= 0) return;
    scene.add({&arrow, segment_model(from, to, std::min(arrow_radius, 0.6 * len)), mat});
  };
  if (miss.norm() > 0.02 * extent) add_arrow(Vector3d::Zero(), miss, kMissColor);
  add_arrow(miss, miss + 0.35 * extent * e_v, kRelVelColor);
  const double axis_len = 0.2 * extent;
  add_arrow(Vector3d::Zero(), axis_len * Vector3d::UnitX(), kAxisR);
  add_arrow(Vector3d::Zero(), axis_len * Vector3d::UnitY(), kAxisT);
  add_arrow(Vector3d::Zero(), axis_len * Vector3d::UnitZ(), kAxisN);

  // Models at a marked scale: both enlarged by the same 1-2-5 factor, so that the larger is
  // about 6 % of the scene (never shrunk).
  const auto model_size = [](const GpuModel& m) { return (m.upper - m.lower).maxCoeff(); };
  const double native =
      std::max<double>({model_size(primary_model), model_size(secondary_model), 1e-3});
  const double model_scale = std::max(1.0, nice_length_at_most(0.06 * extent / native));
  // Each part in its material's colour (a bus and its solar wings apart) with a fifth of the
  // object's colour, so which object is which still reads; a part without a colour of its own
  // takes a light tint of the object's colour.
  const auto add_model = [&](const GpuModel& model, const Matrix4d& pose, const float object[3]) {
    for (size_t k = 0; k < model.meshes.size(); ++k) {
      Material m;
      m.two_sided = true;
      const ModelPart& part = model.parts[k];
      for (int c = 0; c < 3; ++c) {
        m.color[c] = part.has_color ? 0.8f * part.color[c] + 0.2f * object[c]
                                    : 0.55f + 0.45f * object[c] * 0.6f;
      }
      scene.add({model.meshes[k].get(), pose, m});
    }
  };
  add_model(primary_model, model_pose(Matrix3d::Identity(), Vector3d::Zero(), model_scale),
            kPrimaryColor);
  add_model(secondary_model, model_pose(secondary_rtn, miss, model_scale), kSecondaryColor);
  scene.draw(lit_program(ctx), cam, light);

  // Screen-space marks on top: a ring where the hard-body sphere is under 4 px, the scale bar.
  const double px_per_m = px_per_m_at_target(cam, opt.height);
  FlatBatch marks(cam, opt.width, opt.height);
  const double line_px = std::max(1.5, opt.width / 500.0);
  // Each object's dot, so that an ellipsoid smaller than a pixel still shows where it is.
  marks.disk(Vector3d::Zero(), 2.5, rgba4(kPrimaryColor));
  marks.disk(miss, 2.5, rgba4(kSecondaryColor));
  if (in.hbr_m * px_per_m < 4) {
    marks.ring(Vector3d::Zero(), 5, std::max(1.2, 0.6 * line_px), {1.0f, 1.0f, 1.0f, 0.9f});
  }
  const ViewLabel bar_label = add_scale_bar(cam, opt.width, opt.height, line_px, marks);
  marks.draw(flat, false);

  const auto at = [&](const Vector3d& p) { return cam.to_pixels(p, opt.width, opt.height); };
  const auto label = [&](const std::string& text, const Vector3d& p, std::array<float, 3> c) {
    const Eigen::Vector2d q = at(p);
    out.labels.push_back({text, q.x(), q.y(), c});
  };
  label("R", 1.12 * axis_len * Vector3d::UnitX(), kAxisR);
  label("T", 1.12 * axis_len * Vector3d::UnitY(), kAxisT);
  label("N", 1.12 * axis_len * Vector3d::UnitZ(), kAxisN);
  out.labels.push_back(bar_label);
  char scale_text[64];
  std::snprintf(scale_text, sizeof scale_text, "models \u00d7%g", model_scale);
  out.labels.push_back({scale_text, 60, opt.height - 62.0, {0.8f, 0.82f, 0.88f}});
  if (miss.norm() > 0.02 * extent) label("miss", 0.5 * miss, kMissColor);
  label("v rel", miss + 0.38 * extent * e_v, kRelVelColor);

  const Eigen::Vector2d px = at(Vector3d::Zero());
  out.tca_x = px.x();
  out.tca_y = px.y();
  out.image = fb.read_rgb();
  return out;
}

}  // namespace apsis::render
