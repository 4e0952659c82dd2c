// Tests of the scene layer's ellipsoids and the "encounter" view, on every GL backend: the
// rendered silhouette of a known ellipsoid against the projected ellipse of the closed form (the
// dual quadric's image), the view's golden, and the bundled models.
#include "render/views/encounter_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "render/assets/model.h"
#include "render/context/framebuffer.h"
#include "render/scene/lit_program.h"
#include "render/views/ric_view.h"
#include "render/views/scale_bar.h"
#include "tests/support/gl_backends.h"
#include "tests/support/golden.h"

namespace apsis::render {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;

compute::Conjunction default_event() {
  return compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
}

class EncounterTest : public testing::TestWithParam<GlBackend> {};

// The silhouette of the ellipsoid (x - c)^T (k^2 S)^-1 (x - c) = 1 seen by a perspective camera
// is the conic whose dual is P Q* P^T, with P the 3x4 camera matrix to pixels and Q* the dual
// quadric [[k^2 S - c c^T, -c], [-c^T, -1]] (Hartley and Zisserman, section 8.3): a closed form
// that uses S itself, not its eigen-decomposition, which ellipsoid_model draws with. Pixel
// centres more than 0.75 px from the ellipse must be classified alike (inside: drawn white,
// outside: black), and the areas agree within 0.3 % (the 256 x 128 tessellation's chords are
// within 1 - cos(pi/256) of the surface, 0.02 px at this size).
TEST_P(EncounterTest, EllipsoidSilhouetteMatchesProjectedEllipse) {
  const auto ctx = create_offscreen_context(GetParam());
  const int w = 400, h = 300;
  // An ellipsoid with unequal axes, turned about all three axes; some have eigenvectors of
  // determinant -1 (the mirror case of ellipsoid_model).
  const Matrix3d rot =
      (Eigen::AngleAxisd(0.7, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Vector3d::UnitY()) *
       Eigen::AngleAxisd(1.1, Vector3d::UnitX()))
          .toRotationMatrix();
  for (const auto& [sigmas, k] :
       {std::pair{Vector3d(2.0, 1.0, 0.5), 3.0}, std::pair{Vector3d(0.3, 1.6, 0.9), 1.0}}) {
    const Matrix3d cov = rot * sigmas.cwiseAbs2().asDiagonal() * rot.transpose();
    const Vector3d c(0.3, -0.2, 0.1);
    Camera cam;
    cam.fov_y_rad = 35 * M_PI / 180;
    cam.aspect = static_cast<double>(w) / h;
    cam.eye = Vector3d(12, -16, 10) * (k > 2 ? 1.0 : 0.4);
    cam.target = Vector3d(0.1, 0.2, -0.1);
    cam.up = Vector3d::UnitZ();
    cam.near_plane = 1;
    cam.far_plane = 60;

    Framebuffer fb(w, h, 1);
    fb.bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const Mesh sphere(make_sphere(256, 128));
    Material white;
    white.color = {1, 1, 1};
    white.unlit = true;
    Scene scene;
    scene.add({&sphere, ellipsoid_model(c, cov, k), white});
    scene.draw(LitProgram(), cam, Vector3d::UnitZ());
    const RgbImage img = fb.read_rgb();

    // Camera matrix to pixels (origin top left, as Camera::to_pixels).
    const Matrix4d vp = cam.view_projection();
    Eigen::Matrix<double, 3, 4> clip;
    clip << vp.row(0), vp.row(1), vp.row(3);
    Matrix3d to_px;
    to_px << w / 2.0, 0, w / 2.0, 0, -h / 2.0, h / 2.0, 0, 0, 1;
    const Eigen::Matrix<double, 3, 4> P = to_px * clip;
    Matrix4d dual = Matrix4d::Zero();
    dual.topLeftCorner<3, 3>() = k * k * cov - c * c.transpose();
    dual.block<3, 1>(0, 3) = -c;
    dual.block<1, 3>(3, 0) = -c.transpose();
    dual(3, 3) = -1;
    const Matrix3d conic = (P * dual * P.transpose()).inverse();
    const Vector3d centre_px = P * c.homogeneous();
    const double inside_sign =
        std::copysign(1.0, (centre_px / centre_px.z()).dot(conic * (centre_px / centre_px.z())));

    int wrong = 0, expected = 0;
    double drawn = 0;  // the covered area: a partly covered pixel counts its share [px]
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const Vector3d q(x + 0.5, y + 0.5, 1);
        const double f = q.dot(conic * q) * inside_sign;
        const double grad = 2 * (conic * q).head<2>().norm();
        const double distance_px = std::fabs(f) / grad;
        const bool inside = f > 0;  // the side of the conic the centre is on
        const bool white_px = img.at(x, y)[0] > 127;
        drawn += img.at(x, y)[0] / 255.0;
        expected += inside;
        if (distance_px > 0.75 && inside != white_px) ++wrong;
      }
    }
    EXPECT_GT(expected, 2000) << "the ellipse must be large enough to test";
    EXPECT_LT(expected, w * h / 2);
    EXPECT_EQ(wrong, 0) << "pixels off the projected ellipse by more than 0.75 px";
    EXPECT_NEAR(drawn, expected, 0.003 * expected);
  }
}

ViewResult default_encounter(GlContext& ctx) {
  ViewOptions vo;
  vo.width = 640;
  vo.height = 480;
  return render_encounter_view(ctx, encounter_input(default_event()), vo);
}

TEST_P(EncounterTest, DefaultEventGoldenAndDeterministic) {
  const auto ctx = create_offscreen_context(GetParam());
  const ViewResult a = default_encounter(*ctx);
  const ViewResult b = default_encounter(*ctx);
  EXPECT_EQ(a.image.pixels, b.image.pixels) << "same input must give the same bytes";
  EXPECT_GT(a.tca_x, 0);
  EXPECT_LT(a.tca_x, 640);
  EXPECT_GT(a.tca_y, 0);
  EXPECT_LT(a.tca_y, 480);
  // R, T, N, the scale bar, the model scale, miss, v rel.
  ASSERT_GE(a.labels.size(), 5u);
  EXPECT_EQ(a.labels[0].text, "R");
  test::expect_golden(a.image, "render", "encounter_default", report::scene_tolerance(),
                      a.fingerprint);
}

TEST_P(EncounterTest, UnreadableModelIsAnInputErrorNamingTheFile) {
  const auto ctx = create_offscreen_context(GetParam());
  EncounterViewInput in = encounter_input(default_event());
  const std::string bad = (test::source_dir() / "data/events/default.cdm").string();
  in.secondary_model = bad;
  try {
    render_encounter_view(*ctx, in, {160, 120});
    ADD_FAILURE() << "a CDM read as a model";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad);
  }
  in.secondary_model = "/nonexistent/model.glb";
  EXPECT_THROW(render_encounter_view(*ctx, in, {160, 120}), InputError);
}
// The RIC view of the default event (a fast LEO encounter, a short window) and of a GEO event
// (hours), golden on every backend.
TEST_P(EncounterTest, RicViewGoldens) {
  const auto ctx = create_offscreen_context(GetParam());
  ViewOptions vo;
  vo.width = 640;
  vo.height = 480;
  const ViewResult a = render_ric_view(*ctx, encounter_input(default_event()), vo);
  EXPECT_EQ(a.labels.at(1).text, "I");
  test::expect_golden(a.image, "render", "ric_default", report::scene_tolerance(), a.fingerprint);
  const compute::Conjunction geo = compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/casi/geo/geo000001.cdm").string()));
  const ViewResult g = render_ric_view(*ctx, encounter_input(geo), vo);
  test::expect_golden(g.image, "render", "ric_geo000001", report::scene_tolerance(), g.fingerprint);
}

// Where the relative track turns more sharply than the 3-sigma tube is wide, a tube folds
// through itself (the twisted ribbon CARA's TROPICS-like event drew): the view draws the
// 3-sigma ellipsoid at nine points of the track instead and says how far apart. Closed form: a
// secondary on the primary's circular orbit's semi-major axis with eccentricity e circles it in
// RIC on a 2:1 ellipse, a e radially by 2 a e in track (700 m by 1.4 km here), whose radius of
// curvature runs from (a e)^2 / (2 a e) = 350 m to 2.8 km. An isotropic 10 m sigma (a 30 m tube)
// follows it; a 2 km sigma (6 km) cannot.
TEST_P(EncounterTest, RicViewDrawsEllipsoidsWhereATubeWouldFold) {
  const auto ctx = create_offscreen_context(GetParam());
  const double a = 7.0e6, e = 1e-4, mu = compute::kMuEarth;
  EncounterViewInput in;
  in.primary = {{a, 0, 0}, {0, std::sqrt(mu / a), 0}};
  in.secondary = {{a * (1 - e), 0, 0}, {0, std::sqrt(mu / a * (1 + e) / (1 - e)), 0}};
  in.hbr_m = 10;
  ViewOptions vo;
  vo.width = 160;
  vo.height = 120;
  in.primary_cov = in.secondary_cov = 50.0 * Matrix3d::Identity();  // combined sigma 10 m
  EXPECT_EQ(render_ric_view(*ctx, in, vo).ric_ellipsoid_step_s, 0.0);
  in.primary_cov = in.secondary_cov = 2.0e6 * Matrix3d::Identity();  // combined sigma 2 km
  const ViewResult beads = render_ric_view(*ctx, in, vo);
  EXPECT_NEAR(beads.ric_ellipsoid_step_s, 2 * ric_window_s(in) / 8, 1e-9);
  // The default event and geo000001 keep their tubes (their goldens above).
  EXPECT_EQ(render_ric_view(*ctx, encounter_input(default_event()), vo).ric_ellipsoid_step_s, 0.0);
  const auto tropics = test::shared_dir() / "cdm-samples/nasa-cara/pc-test-cases" /
                       "000048901_conj_000048903_20211219_182317_20211217_232706.cdm";
  if (!std::filesystem::exists(tropics)) GTEST_SKIP() << tropics << " absent";
  const ViewResult t = render_ric_view(
      *ctx,
      encounter_input(compute::conjunction_from_cdm(compute::read_cdm_file(tropics.string()))), vo);
  EXPECT_GT(t.ric_ellipsoid_step_s, 0.0);
  std::vector<std::string> texts;
  for (const ViewLabel& l : t.labels) texts.push_back(l.text);
  for (const char* s : {"TCA", "TCA \u2212 48 min", "TCA + 48 min"}) {
    EXPECT_NE(std::find(texts.begin(), texts.end(), s), texts.end()) << s;
  }
}

APSIS_ALL_GL_BACKENDS(EncounterTest);

// Two objects on one circular orbit, the secondary an angle d ahead: in the primary's rotating
// RIC frame it stays at (a (cos d - 1), a sin d, 0) for all time (closed form). And at TCA the
// track is the miss vector.
TEST(RicTrack, CoOrbitalObjectStandsStill) {
  const double a = 7.0e6, mu = compute::kMuEarth, v = std::sqrt(mu / a), d = 1e-3;
  const compute::CartesianState p{{a, 0, 0}, {0, v, 0}};
  const compute::CartesianState s{{a * std::cos(d), a * std::sin(d), 0},
                                  {-v * std::sin(d), v * std::cos(d), 0}};
  const RicTrack t = relative_track_ric(p, s, 3000.0, 31);
  const Vector3d expected(a * (std::cos(d) - 1), a * std::sin(d), 0);
  for (const Vector3d& q : t.position) EXPECT_LT((q - expected).norm(), 1e-4) << q.transpose();
  const compute::Conjunction c = default_event();
  const RicTrack at_tca = relative_track_ric({c.primary.r_eci, c.primary.v_eci},
                                             {c.secondary.r_eci, c.secondary.v_eci}, 10.0, 3);
  const Matrix3d rtn = compute::rtn_to_inertial(c.primary.r_eci, c.primary.v_eci);
  EXPECT_LT((at_tca.position[1] - rtn.transpose() * (c.secondary.r_eci - c.primary.r_eci)).norm(),
            1e-6);
}

// The departure from the straight line of two circular orbits, closed form: the primary on
// radius a1 in the x-y plane, the secondary on a2 in a plane turned by i about x, both on the x
// axis at TCA, so r_rel(t) = a2 (cos w2 t, cos i sin w2 t, sin i sin w2 t) - a1 (cos w1 t,
// sin w1 t, 0), against r_rel(0) + v_rel(0) t; isotropic covariance, so the Mahalanobis length
// is |departure| / sigma. GEO radii 100 m apart and 1e-4 rad: a 4 m/s slow encounter.
TEST(EncounterShape, BendOfCircularOrbitsMatchesTheClosedForm) {
  const double mu = compute::kMuEarth, a1 = 42164.0e3, a2 = a1 + 100.0, inc = 1e-4;
  const double w1 = std::sqrt(mu / (a1 * a1 * a1)), w2 = std::sqrt(mu / (a2 * a2 * a2));
  const auto r1 = [&](double t) {
    return Vector3d(a1 * std::cos(w1 * t), a1 * std::sin(w1 * t), 0);
  };
  const auto r2 = [&](double t) {
    return Vector3d(a2 * std::cos(w2 * t), a2 * std::cos(inc) * std::sin(w2 * t),
                    a2 * std::sin(inc) * std::sin(w2 * t));
  };
  EncounterViewInput in;
  in.primary = {r1(0), {0, a1 * w1, 0}};
  in.secondary = {r2(0), {0, a2 * w2 * std::cos(inc), a2 * w2 * std::sin(inc)}};
  const double sigma = 3.0;  // each object's, so the combined is sqrt(2) sigma [m]
  in.primary_cov = in.secondary_cov = sigma * sigma * Matrix3d::Identity();
  in.hbr_m = 10;
  const EncounterShape shape = encounter_shape(in);
  ASSERT_GT(shape.duration_s, 1.0);
  double expected = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = shape.tau0_s + (shape.tau1_s - shape.tau0_s) * k / 1000.0;
    const Vector3d line = (r2(0) - r1(0)) + (in.secondary.v - in.primary.v) * t;
    expected = std::max(expected, (r2(t) - r1(t) - line).norm() / (std::sqrt(2.0) * sigma));
  }
  std::printf("circular orbits: %.4g s, bend %.4g sigma\n", shape.duration_s, expected);
  EXPECT_GT(expected, 1e-4);
  EXPECT_NEAR(shape.bend_sigma, expected, 1e-2 * expected);
}

// The default LEO encounter (7.7 km/s, 0.13 s) and the GEO event geo000001 (7.5 m/s, 503 s:
// slow, but its track bends by 0.01 sigma against a 5 km in-track sigma) keep the close-up;
// CARA's TROPICS-like 0.33 m/s CDM gets the RIC view.
TEST(EncounterShape, ChoosesTheRicViewForSlowLongEncounters) {
  const EncounterShape leo = encounter_shape(encounter_input(default_event()));
  EXPECT_FALSE(leo.ric_view) << leo.bend_sigma;
  EXPECT_LT(leo.bend_sigma, 0.01);
  const EncounterShape geo =
      encounter_shape(encounter_input(compute::conjunction_from_cdm(compute::read_cdm_file(
          (test::source_dir() / "data/events/casi/geo/geo000001.cdm").string()))));
  EXPECT_FALSE(geo.ric_view) << geo.bend_sigma;
  // The decision's usage check says "encounter lasts 498 s" (CARA's 2 dtau of the closest
  // approach's time sigma, 5.87 sigma each way); the 3-sigma Coppola bounds measured here are
  // about 3 / (sqrt 2 x 5.87) of it.
  EXPECT_NEAR(geo.duration_s, 498 * 3 / (std::sqrt(2.0) * 5.87237), 10);
  const auto tropics = test::shared_dir() / "cdm-samples/nasa-cara/pc-test-cases" /
                       "000048901_conj_000048903_20211219_182317_20211217_232706.cdm";
  if (!std::filesystem::exists(tropics)) GTEST_SKIP() << tropics << " absent";
  const EncounterShape slow = encounter_shape(
      encounter_input(compute::conjunction_from_cdm(compute::read_cdm_file(tropics.string()))));
  EXPECT_TRUE(slow.ric_view) << slow.bend_sigma;
  std::printf(
      "bend over the encounter: LEO %.3g sigma (%.3g s), geo000001 %.3g sigma (%.3g s), "
      "0.33 m/s %.3g sigma (%.3g s)\n",
      leo.bend_sigma, leo.duration_s, geo.bend_sigma, geo.duration_s, slow.bend_sigma,
      slow.duration_s);
}

// A covariance of rank 2 (or 0: a CDM with a zero block) still gives an invertible model
// transform, so the lit shader's normals (its inverse transpose) stay finite; the kept axis is
// a millionth of the longest. The axes of a full-rank one are k sqrt(eigenvalue), closed form.
TEST(Ellipsoid, DegenerateCovarianceKeepsFiniteNormals) {
  Matrix3d flat = Matrix3d::Zero();
  flat(0, 0) = 4;
  flat(1, 1) = 9;
  for (const Matrix3d& cov : {flat, Matrix3d::Zero().eval()}) {
    const Matrix3d m = ellipsoid_model(Vector3d::Zero(), cov, 3).topLeftCorner<3, 3>();
    EXPECT_TRUE(m.inverse().allFinite()) << m;
  }
  const Matrix3d m = ellipsoid_model(Vector3d::Zero(), flat, 3).topLeftCorner<3, 3>();
  const Eigen::JacobiSVD<Matrix3d> svd(m);
  EXPECT_NEAR(svd.singularValues()(0), 9.0, 1e-12);  // 3 x sqrt(9)
  EXPECT_NEAR(svd.singularValues()(1), 6.0, 1e-12);  // 3 x sqrt(4)
  EXPECT_NEAR(svd.singularValues()(2), 9e-6, 1e-12);
}

TEST(NiceLength, OneTwoFive) {
  EXPECT_DOUBLE_EQ(nice_length_at_most(730), 500);
  EXPECT_DOUBLE_EQ(nice_length_at_most(230), 200);
  EXPECT_DOUBLE_EQ(nice_length_at_most(0.19), 0.1);
  EXPECT_DOUBLE_EQ(nice_length_at_most(1000), 1000);
  EXPECT_DOUBLE_EQ(nice_length_at_most(0), 0);
}

// The scale bar of the close-up and the RIC view, closed form: a camera 1000 m from its target
// with a 30 degree field sees 2 x 1000 tan 15 deg = 535.9 m over 480 px, 0.8957 px/m; a quarter
// of 640 px is 178.6 m, so the bar is 100 m, 89.6 px, from 22 px in at the bottom left, and its
// label says so 16 px above it (the bar's ticks are 18 px from the bottom).
TEST(ScaleBar, LengthAndPlaceInPixels) {
  Camera cam;
  cam.fov_y_rad = 30.0 * 3.14159265358979323846 / 180.0;
  cam.aspect = 640.0 / 480.0;
  cam.target = Vector3d::Zero();
  cam.eye = Vector3d(0, 0, 1000);
  cam.up = Vector3d::UnitY();
  const double px_per_m = 480 / (2 * 1000 * std::tan(cam.fov_y_rad / 2));
  EXPECT_NEAR(px_per_m_at_target(cam, 480), px_per_m, 1e-12);
  FlatBatch marks(cam, 640, 480);
  const ViewLabel l = add_scale_bar(cam, 640, 480, 2.0, marks);
  EXPECT_EQ(l.text, "100 m");
  EXPECT_NEAR(l.x, 22 + 0.5 * 100 * px_per_m, 1e-6);
  EXPECT_NEAR(l.y, 480 - 18 - 16, 1e-6);
}

// The bundled models load and have the sizes make_models.cpp builds them with [m].
TEST(Models, BundledModelsByObjectTypeAndSize) {
  struct Case {
    const char* type;
    double x, y, z;  // bounding box sizes
  };
  // Satellite: bus -0.8 to 0.8 in x, dish 0.3 +/- 0.55; wings at +/-(1.1 + 1.8) +/- 1.8 in y;
  // dish rim at z = -1.15, bus top at 0.6. Rocket body: nozzle rim at x = -4.2 to the dome's
  // tip at 3.5, 2.4 across.
  for (const Case& c : {Case{"PAYLOAD", 1.65, 9.4, 1.75}, Case{"ROCKET BODY", 7.7, 2.4, 2.4}}) {
    const MeshData m = load_model(bundled_model_path(c.type)).merged();
    Eigen::Vector3f lo = m.positions[0], hi = m.positions[0];
    for (const auto& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Eigen::Vector3f size = hi - lo;
    EXPECT_NEAR(size.x(), c.x, 1e-3) << c.type;
    EXPECT_NEAR(size.y(), c.y, 1e-3) << c.type;
    EXPECT_NEAR(size.z(), c.z, 1e-3) << c.type;
    EXPECT_GT(m.indices.size(), 300u);
  }
  EXPECT_EQ(bundled_model_path("DEBRIS"), bundled_model_path("UNKNOWN"));
  EXPECT_NE(bundled_model_path("DEBRIS"), bundled_model_path("PAYLOAD"));
  EXPECT_EQ(bundled_model_path("rocket body"), bundled_model_path("ROCKET BODY"));
  EXPECT_GT(load_model(bundled_model_path("DEBRIS")).merged().indices.size(), 30u);
}

// The bundled satellite keeps its materials one mesh each (issue 13: every model had one): the
// colours are the Kd lines of data/models/satellite.mtl, read here as text. Drawn with the lit
// program, a wing's pixels are the cells' dark blue and the bus's the foil's gold; golden on
// every backend.
class ModelMaterialsTest : public testing::TestWithParam<GlBackend> {};

TEST_P(ModelMaterialsTest, SatelliteKeepsAColourAPart) {
  std::map<std::string, std::array<float, 3>> kd;
  {
    std::ifstream mtl(test::source_dir() / "data/models/satellite.mtl");
    std::string line, name;
    while (std::getline(mtl, line)) {
      std::istringstream ls(line);
      std::string key;
      ls >> key;
      if (key == "newmtl") ls >> name;
      if (key == "Kd") ls >> kd[name][0] >> kd[name][1] >> kd[name][2];
    }
  }
  ASSERT_EQ(kd.size(), 4u);
  const ModelData model = load_model(bundled_model_path("PAYLOAD"));
  ASSERT_EQ(model.parts.size(), 4u);
  for (const ModelPart& part : model.parts) {
    ASSERT_TRUE(kd.count(part.material)) << part.material;
    EXPECT_TRUE(part.has_color) << part.material;
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(part.color[c], kd[part.material][c]);
  }

  const auto ctx = create_offscreen_context(GetParam());
  const GpuModel gpu(model);
  const int w = 320, h = 240;
  Framebuffer fb(w, h, 4);
  fb.bind();
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  Camera cam;
  cam.aspect = static_cast<double>(w) / h;
  cam.eye = Vector3d(6, -4, 9);  // above the wings' sunny face, off the bus's corner
  cam.target = Vector3d::Zero();
  cam.up = Vector3d::UnitZ();
  frame_points(cam, {Vector3d(0, 4.7, 0), Vector3d(0, -4.7, 0), Vector3d(0, 0, -1.2)}, 0.9);
  Scene scene;
  for (size_t k = 0; k < gpu.meshes.size(); ++k) {
    Material m;
    m.color = gpu.parts[k].color;
    m.two_sided = true;
    scene.add({gpu.meshes[k].get(), Matrix4d::Identity(), m});
  }
  scene.draw(lit_program(*ctx), cam, Vector3d(0.3, -0.2, 1).normalized());
  const RgbImage img = fb.read_rgb();
  const auto pixel = [&](const Vector3d& p) {
    const Eigen::Vector2d q = cam.to_pixels(p, w, h);
    const size_t at = 3 * (static_cast<size_t>(q.y()) * w + static_cast<size_t>(q.x()));
    return std::array<int, 3>{img.pixels[at], img.pixels[at + 1], img.pixels[at + 2]};
  };
  const auto wing = pixel(Vector3d(0, 3.2, 0.02)), bus = pixel(Vector3d(0.2, 0.1, 0.6));
  EXPECT_GT(wing[2], wing[0] + 30)
      << "wing not blue: " << wing[0] << " " << wing[1] << " " << wing[2];
  EXPECT_GT(bus[0], bus[2] + 60) << "bus not gold: " << bus[0] << " " << bus[1] << " " << bus[2];
  test::expect_golden(img, "render", "model_satellite", report::scene_tolerance(),
                      ctx->fingerprint());
}

APSIS_ALL_GL_BACKENDS(ModelMaterialsTest);

// A glTF 2.0 file (one triangle, its buffer embedded as base64) loads through assimp.
TEST(Models, ReadsGltf) {
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1};  // 3 pos, 3 nrm
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (size_t i = 0; i < sizeof data; i += 3) {
    const unsigned v = bytes[i] << 16 | bytes[i + 1] << 8 | bytes[i + 2];  // 72 bytes: no padding
    for (int s = 18; s >= 0; s -= 6) enc += b64[(v >> s) & 63];
  }
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1}}]}],
    "buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)" +
                           enc + R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":36}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,2,0]},
                 {"bufferView":1,"componentType":5126,"count":3,"type":"VEC3"}]})";
  const auto path = test::build_dir() / "test-artifacts/triangle.gltf";
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << gltf;
  const ModelData model = load_model(path.string());
  ASSERT_EQ(model.parts.size(), 1u);
  EXPECT_FALSE(model.parts[0].has_color) << "a file without materials has no colour of its own";
  const MeshData m = model.merged();
  ASSERT_EQ(m.indices.size(), 3u);
  float ymax = 0;
  for (const auto& p : m.positions) ymax = std::max(ymax, p.y());
  EXPECT_FLOAT_EQ(ymax, 2.0f);
}

// data/models is what data/generate/make_models.cpp writes, byte for byte.
TEST(Models, GeneratorReproducesTheBundledFiles) {
  const auto dir = test::build_dir() / "test-artifacts/models";
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(APSIS_MAKE_MODELS) + " " + dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* f : {"satellite.obj", "satellite.mtl", "rocket_body.obj", "rocket_body.mtl",
                        "debris.obj", "debris.mtl"}) {
    const auto read = [](const std::filesystem::path& p) {
      std::ifstream in(p);
      std::stringstream ss;
      ss << in.rdbuf();
      return ss.str();
    };
    EXPECT_EQ(read(dir / f), read(test::source_dir() / "data/models" / f))
        << f << " differs: rerun build/data/apsis_make_models data/models";
  }
}

}  // namespace
}  // namespace apsis::render
