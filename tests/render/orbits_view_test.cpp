// Tests of render/: the GL context, the framebuffer, PNG round trip, and the "orbits" view
// (golden image, determinism, framing from LEO to GEO).
#include "render/views/orbits_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"
#include "compute/propagate/kepler_elements.h"
#include "render/context/gl_context.h"
#include "render/image/rgb_image.h"
#include "tests/support/golden.h"

namespace apsis::render {
namespace {

compute::Conjunction default_event() {
  return compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
}

TEST(GlContext, OsMesaGivesACoreContext) {
  const auto ctx = create_offscreen_context();
  const std::string fp = ctx->fingerprint();
  EXPECT_NE(fp.find("Core Profile"), std::string::npos) << fp;
  EXPECT_EQ(ctx->backend(), "osmesa");
}

TEST(RgbImage, PngRoundTrip) {
  RgbImage img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      img.at(x, y)[0] = static_cast<uint8_t>(x * 30);
      img.at(x, y)[1] = static_cast<uint8_t>(y * 50);
      img.at(x, y)[2] = 200;
    }
  const auto path = test::build_dir() / "test-artifacts/roundtrip.png";
  write_png(path.string(), img);
  const RgbImage back = read_png(path.string());
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.pixels, img.pixels);
  EXPECT_EQ(encode_png(img), encode_png(back));  // no time chunk: same image, same bytes
  EXPECT_THROW(read_png((test::source_dir() / "data/events/default.cdm").string()), InputError);
}

TEST(OrbitsView, DefaultEventGoldenAndDeterministic) {
  ViewOptions opt;
  opt.width = 640;
  opt.height = 480;
  const ViewResult a = render_orbits_view(orbits_input(default_event()), opt);
  const ViewResult b = render_orbits_view(orbits_input(default_event()), opt);
  EXPECT_EQ(a.image.pixels, b.image.pixels) << "same input must give the same bytes";
  EXPECT_EQ(a.image.width, 640);
  EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
  // The TCA marker is inside the picture.
  EXPECT_GT(a.tca_x, 0);
  EXPECT_LT(a.tca_x, 640);
  EXPECT_GT(a.tca_y, 0);
  EXPECT_LT(a.tca_y, 480);
  test::expect_golden(a.image, "render", "orbits_default", report::scene_tolerance(),
                      a.fingerprint);
}

// The share of pixels that are neither background nor Earth-blue, i.e. orbit lines: LEO to GEO
// must all show both orbits inside the frame.
TEST(OrbitsView, FramesLeoToGeo) {
  const double deg = M_PI / 180;
  for (const double alt_km : {400.0, 20200.0, 35786.0}) {
    const double a = compute::kEarthRadius + alt_km * 1e3;
    const auto s1 = compute::cartesian_from_elements({a, 0.001, 55 * deg, 0.3, 0.2, 0.4});
    auto s2 = compute::cartesian_from_elements({a, 0.002, 10 * deg, 1.3, 0.2, 0.1});
    s2.r = s1.r + compute::Vector3d(100, 0, 0);
    ViewOptions opt;
    opt.width = 320;
    opt.height = 240;
    const ViewResult v = render_orbits_view({compute::Epoch{}, s1, s2}, opt);
    EXPECT_GT(v.tca_x, 0) << alt_km;
    EXPECT_LT(v.tca_x, 320) << alt_km;
    EXPECT_GT(v.tca_y, 0) << alt_km;
    EXPECT_LT(v.tca_y, 240) << alt_km;
    // The frame's border rows are background: the orbits do not run off the picture.
    int lit = 0;
    for (int x = 0; x < 320; ++x) {
      for (int y : {0, 239}) {
        const uint8_t* p = v.image.at(x, y);
        if (p[0] > 60 || p[1] > 60) ++lit;
      }
    }
    EXPECT_EQ(lit, 0) << "orbit cut by the frame at " << alt_km << " km";
  }
}

TEST(OrbitsView, MissingTextureIsAWarningNotAFailure) {
  setenv("APSIS_EARTH_TEXTURE", "/nonexistent/earth.jpg", 1);
  ViewOptions opt;
  opt.width = 160;
  opt.height = 120;
  const ViewResult v = render_orbits_view(orbits_input(default_event()), opt);
  unsetenv("APSIS_EARTH_TEXTURE");
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("plain sphere"), std::string::npos);
}

}  // namespace
}  // namespace apsis::render
