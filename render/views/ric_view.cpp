#include "render/views/ric_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "compute/conjunction/coppola.h"
#include "compute/frames/rtn.h"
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
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<float, 3> kAxisR{0.835f, 0.369f, 0.0f};
constexpr std::array<float, 3> kAxisI{0.941f, 0.894f, 0.259f};
constexpr std::array<float, 3> kAxisC{0.800f, 0.475f, 0.655f};

// A tube around the polyline whose section at each point is the k-sigma ellipse of `cov`'s
// marginal in the plane normal to the path there.
MeshData make_tube(const std::vector<Vector3d>& path, const Matrix3d& cov, double k, int sides) {
  MeshData m;
  const size_t n = path.size();
  Vector3d prev_u = Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Vector3d t = (path[std::min(i + 1, n - 1)] - path[i == 0 ? 0 : i - 1]).normalized();
    // A section frame carried along the path without twisting.
    Vector3d u = prev_u - prev_u.dot(t) * t;
    if (u.norm() < 1e-6) {
      u = t.cross(std::fabs(t.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY());
    }
    u.normalize();
    prev_u = u;
    const Vector3d v = t.cross(u);
    Eigen::Matrix<double, 3, 2> basis;
    basis << u, v;
    const Eigen::Matrix2d marginal = basis.transpose() * cov * basis;
    const Eigen::LLT<Eigen::Matrix2d> llt(marginal + 1e-12 * Eigen::Matrix2d::Identity());
    const Eigen::Matrix2d l = llt.matrixL();
    const Eigen::Matrix2d l_inv_t = l.inverse().transpose();
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * kPi * s / sides;
      const Eigen::Vector2d unit(std::cos(a), std::sin(a));
      const Eigen::Vector2d q = k * l * unit;
      const Eigen::Vector2d nrm = l_inv_t * unit;  // the ellipse's normal at q
      m.positions.push_back((path[i] + basis * q).cast<float>());
      m.normals.push_back((basis * nrm).normalized().cast<float>());
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    for (int s = 0; s < sides; ++s) {
      const auto a = static_cast<uint32_t>(i * sides + s);
      const auto b = static_cast<uint32_t>(i * sides + (s + 1) % sides);
      const uint32_t c = a + sides, d = b + sides;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  }
  return m;
}

// Whether a tube of k-sigma sections of `cov` can follow `path` without folding through itself:
// everywhere its section's largest radius is under half the path's radius of curvature there
// (the turn of the tangent between neighbouring points over their distance). CARA's
// TROPICS-like 0.33 m/s event fails it by far: its relative orbit turns on a 500 m radius
// across a 6 km in-track extent.
bool tube_follows_path(const std::vector<Vector3d>& path, const Matrix3d& cov, double k) {
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const Vector3d a = path[i] - path[i - 1], b = path[i + 1] - path[i];
    const double step = 0.5 * (a.norm() + b.norm());
    if (!(step > 0)) continue;
    const double turn = (b.normalized() - a.normalized()).norm();  // radians, small angles
    // The section's largest radius: k times the largest sigma of cov projected on the plane
    // normal to the tangent (the tube's section, make_tube).
    const Vector3d t = (a + b).normalized();
    const Matrix3d normal_plane = Matrix3d::Identity() - t * t.transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(normal_plane * cov * normal_plane,
                                                      Eigen::EigenvaluesOnly);
    const double radius = k * std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
    if (radius * turn > 0.5 * step) return false;
  }
  return true;
}

}  // namespace

RicTrack relative_track_ric(const compute::CartesianState& p, const compute::CartesianState& s,
                            double window_s, int samples) {
  RicTrack track;
  for (int k = 0; k < samples; ++k) {
    const double t = window_s * (2.0 * k / (samples - 1) - 1.0);
    const compute::CartesianState pk = compute::propagate_two_body(p, t);
    const compute::CartesianState sk = compute::propagate_two_body(s, t);
    const Matrix3d ric = compute::rtn_to_inertial(pk.r, pk.v);
    track.t_s.push_back(t);
    track.position.push_back(ric.transpose() * (sk.r - pk.r));
  }
  return track;
}

double ric_window_s(const EncounterViewInput& in) {
  const Matrix3d combined = in.primary_cov + in.secondary_cov;
  const double extent = 3 * std::sqrt(std::max(combined.eigenvalues().real().maxCoeff(), 0.0));
  const double speed = (in.secondary.v - in.primary.v).norm();
  double period = compute::orbital_period(in.primary);
  if (!std::isfinite(period)) period = 4 * 3600.0;
  const double w = speed > 0 ? 4 * std::max(extent, in.hbr_m) / speed : 0.5 * period;
  return std::clamp(w, 1.0, 0.5 * period);
}

EncounterShape encounter_shape(const EncounterViewInput& in) {
  const Vector3d r = in.secondary.r - in.primary.r, v = in.secondary.v - in.primary.v;
  const Matrix3d cov = in.primary_cov + in.secondary_cov;
  // Coppola's bounds for gamma = erfc(3 / sqrt 2) = 0.0027: the span in which the secondary is
  // within 3 sigma of reaching the sphere, where the Pc's probability lies (the departure grows
  // as t^2: the 1e-16 bounds, 5.9 sigma each way, would weigh where nothing is left).
  const compute::CoppolaBounds bounds =
      compute::coppola_bounds(r, v, cov, in.hbr_m, std::erfc(3 / std::sqrt(2.0)));
  double half_period =
      0.5 * std::min(compute::orbital_period(in.primary), compute::orbital_period(in.secondary));
  if (!std::isfinite(half_period)) half_period = 2 * 3600.0;  // a hyperbolic state: 2 h
  EncounterShape shape;
  shape.tau0_s = std::isfinite(bounds.tau0) ? std::max(bounds.tau0, -half_period) : -half_period;
  shape.tau1_s = std::isfinite(bounds.tau1) ? std::min(bounds.tau1, half_period) : half_period;
  shape.duration_s = shape.tau1_s - shape.tau0_s;
  // The Mahalanobis length through the covariance's Cholesky factor; a rank-deficient one is
  // kept invertible at 1e-12 of its trace (a departure along a zero variance is then large,
  // as it is).
  const Eigen::LLT<Matrix3d> llt(cov + 1e-12 * std::max(cov.trace(), 1e-6) * Matrix3d::Identity());
  constexpr int kSamples = 201;  // the departure grows as t^2: its largest is at an end
  for (int k = 0; k < kSamples; ++k) {
    const double t = shape.tau0_s + shape.duration_s * k / (kSamples - 1);
    const Vector3d track = compute::propagate_two_body(in.secondary, t).r -
                           compute::propagate_two_body(in.primary, t).r;
    const Vector3d departure = track - (r + v * t);
    shape.bend_sigma = std::max(shape.bend_sigma, llt.matrixL().solve(departure).norm());
  }
  shape.ric_view = shape.bend_sigma >= kRicViewBendSigma;
  return shape;
}

ViewResult render_ric_view(GlContext& ctx, const EncounterViewInput& in, const ViewOptions& opt) {
  ctx.make_current();
  ViewResult out;
  out.fingerprint = ctx.fingerprint();
  const double window = ric_window_s(in);
  const RicTrack track = relative_track_ric(in.primary, in.secondary, window);
  const Matrix3d ric = compute::rtn_to_inertial(in.primary.r, in.primary.v);
  const Matrix3d combined = ric.transpose() * (in.primary_cov + in.secondary_cov) * ric;

  Framebuffer& fb = framebuffer(ctx, opt.width, opt.height, 4);
  fb.bind();
  glDisable(GL_DITHER);

  // The 3-sigma region along the track: a tube where it can follow the track, else the 3-sigma
  // ellipsoid at nine points of it (the tube's true shape, the ellipsoids' union, shown by its
  // members).
  const bool as_tube = tube_follows_path(track.position, combined, 3.0);
  constexpr int kBeads = 9;
  std::vector<size_t> beads;
  if (!as_tube) {
    for (int b = 0; b < kBeads; ++b)
      beads.push_back(b * (track.position.size() - 1) / (kBeads - 1));
    out.ric_ellipsoid_step_s = 2 * window / (kBeads - 1);
  }
  const MeshData tube_data = as_tube ? make_tube(track.position, combined, 3.0, 40) : MeshData{};
  std::vector<Vector3d> framed = track.position;
  for (const auto& p : tube_data.positions) framed.push_back(p.cast<double>());
  {
    // The ellipsoids' extents: each axis's half-length k sigma_axis about its centre.
    const Vector3d half = 3.0 * combined.diagonal().cwiseMax(0.0).cwiseSqrt();
    for (size_t i : beads) {
      framed.push_back(track.position[i] + half);
      framed.push_back(track.position[i] - half);
    }
  }
  framed.push_back(Vector3d::Zero());
  {
    // The axes are 18 % of the scene's size: frame their tips too.
    Vector3d l0 = framed.front(), h0 = framed.front();
    for (const Vector3d& p : framed) l0 = l0.cwiseMin(p), h0 = h0.cwiseMax(p);
    const double size = std::max((h0 - l0).norm(), 1.0);
    for (int k = 0; k < 3; ++k) framed.push_back(0.2 * size * Vector3d::Unit(k));
  }
  Vector3d lo = framed.front(), hi = framed.front();
  for (const Vector3d& p : framed) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = std::max((hi - lo).norm(), 1.0);

  Camera cam;
  cam.fov_y_rad = 30.0 * kPi / 180.0;
  cam.aspect = static_cast<double>(opt.width) / opt.height;
  const Vector3d dir = Vector3d(0.45, -0.55, 0.70).normalized();  // R, I, C
  cam.target = 0.5 * (lo + hi);
  cam.eye = cam.target + 3 * extent * dir;
  cam.up = (Vector3d::UnitX() - Vector3d::UnitX().dot(dir) * dir).normalized();
  frame_points(cam, framed, 0.86);

  const ShaderProgram& flat = flat_program(ctx);
  draw_background_gradient(flat);
  const Vector3d forward = (cam.target - cam.eye).normalized();
  const Vector3d right = forward.cross(cam.up).normalized();
  const Vector3d light = (-0.7 * forward + 0.5 * cam.up - 0.45 * right).normalized();

  const std::unique_ptr<Mesh> tube = as_tube ? std::make_unique<Mesh>(tube_data) : nullptr;
  const Mesh& sphere = ctx.resource<Mesh>(
      "sphere:128x64", [] { return std::make_unique<Mesh>(make_sphere(128, 64)); });
  const Mesh& arrow = ctx.resource<Mesh>(
      "arrow", [] { return std::make_unique<Mesh>(make_arrow(0.02, 0.06, 0.2)); });
  Scene scene;
  {
    Material m;
    m.color = {kSecondaryColor[0], kSecondaryColor[1], kSecondaryColor[2]};
    m.opacity = 0.16f;
    m.rim = 0.8f;
    m.specular = 0.1f;
    m.two_sided = true;
    if (as_tube) scene.add({tube.get(), Eigen::Matrix4d::Identity(), m, 0, extent});
    m.two_sided = false;
    m.opacity = 0.22f;
    for (size_t k = 0; k < beads.size(); ++k) {
      scene.add({&sphere, ellipsoid_model(track.position[beads[k]], combined, 3.0), m,
                 static_cast<int>(2 + k), extent});
    }
  }
  if (in.hbr_m > 0) {
    Material hbr;
    hbr.color = {0.95f, 0.95f, 0.97f};
    hbr.opacity = 0.5f;
    hbr.rim = 0.6f;
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() *= in.hbr_m;
    scene.add({&sphere, m, hbr, 1, in.hbr_m});
  }
  const double axis_len = 0.18 * extent;
  const auto add_axis = [&](const Vector3d& to, const std::array<float, 3>& c) {
    Material m;
    m.color = c;
    m.ambient = 0.45f;
    scene.add({&arrow, segment_model(Vector3d::Zero(), to, 0.2 * extent), m});
  };
  add_axis(axis_len * Vector3d::UnitX(), kAxisR);
  add_axis(axis_len * Vector3d::UnitY(), kAxisI);
  add_axis(axis_len * Vector3d::UnitZ(), kAxisC);
  scene.draw(lit_program(ctx), cam, light);

  // The track over the tube, and the secondary's place at TCA.
  const double line_px = std::max(1.5, opt.width / 450.0);
  FlatBatch marks(cam, opt.width, opt.height);
  marks.polyline(track.position, line_px,
                 {kSecondaryColor[0], kSecondaryColor[1], kSecondaryColor[2], 1.0f});
  const Vector3d at_tca = track.position[track.position.size() / 2];
  marks.disk(at_tca, 3.5, {kSecondaryColor[0], kSecondaryColor[1], kSecondaryColor[2], 1.0f});
  for (size_t i : beads) {
    marks.disk(track.position[i], 2.5,
               {kSecondaryColor[0], kSecondaryColor[1], kSecondaryColor[2], 1.0f});
  }
  marks.disk(Vector3d::Zero(), 3, {kPrimaryColor[0], kPrimaryColor[1], kPrimaryColor[2], 1.0f});
  const ViewLabel bar_label = add_scale_bar(cam, opt.width, opt.height, line_px, marks);
  marks.draw(flat, false);

  const auto at = [&](const Vector3d& p) { return cam.to_pixels(p, opt.width, opt.height); };
  const auto label = [&](const std::string& text, const Vector3d& p, std::array<float, 3> c) {
    const Eigen::Vector2d q = at(p);
    out.labels.push_back({text, q.x(), q.y(), c});
  };
  label("R", 1.12 * axis_len * Vector3d::UnitX(), kAxisR);
  label("I", 1.12 * axis_len * Vector3d::UnitY(), kAxisI);
  label("C", 1.12 * axis_len * Vector3d::UnitZ(), kAxisC);
  out.labels.push_back(bar_label);
  // TCA at its point, the window's ends at theirs (the track's direction of travel).
  const auto time_text = [](double t) {
    char buf[48];
    if (std::fabs(t) >= 120) {
      std::snprintf(buf, sizeof buf, "TCA %s %.0f min", t < 0 ? "\u2212" : "+", std::fabs(t) / 60);
    } else {
      std::snprintf(buf, sizeof buf, "TCA %s %.3g s", t < 0 ? "\u2212" : "+", std::fabs(t));
    }
    return std::string(buf);
  };
  const std::array<float, 3> track_colour{kSecondaryColor[0], kSecondaryColor[1],
                                          kSecondaryColor[2]};
  // TCA's label above its point, the ends' below theirs: the track can come back near TCA (a
  // relative orbit's loop), and the labels must not cover each other there.
  const double offset_px = 0.018 * opt.height;
  label("TCA", at_tca, track_colour);
  out.labels.back().y -= offset_px;
  label(time_text(-window), track.position.front(), track_colour);
  out.labels.back().y += offset_px;
  label(time_text(window), track.position.back(), track_colour);
  out.labels.back().y += offset_px;
  const Eigen::Vector2d px = at(at_tca);
  out.tca_x = px.x();
  out.tca_y = px.y();
  out.image = fb.read_rgb();
  return out;
}

}  // namespace apsis::render
