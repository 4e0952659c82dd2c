// Tests of render/: the GL context, the framebuffer, PNG round trip, and the "orbits" view
// (golden image, determinism, framing from LEO to GEO).
#include "render/views/orbits_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"
#include "compute/propagate/kepler_elements.h"
#include "render/context/gl_context.h"
#include "render/image/rgb_image.h"
#include "tests/support/gl_backends.h"
#include "tests/support/golden.h"

namespace apsis::render {
namespace {

compute::Conjunction default_event() {
  return compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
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

// The same golden on every backend (both run llvmpipe).
class OrbitsViewBackends : public testing::TestWithParam<GlBackend> {};

TEST_P(OrbitsViewBackends, DefaultEventGoldenAndDeterministic) {
  ViewOptions opt;
  opt.width = 640;
  opt.height = 480;
  const auto ctx = create_offscreen_context(GetParam());
  const ViewResult a = render_orbits_view(*ctx, orbits_input(default_event()), opt);
  const ViewResult b = render_orbits_view(*ctx, orbits_input(default_event()), opt);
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
APSIS_ALL_GL_BACKENDS(OrbitsViewBackends);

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

// The box of the lit pixels (orbit lines, the day side) of a picture, as margins [fraction of
// the side]: the background gradient stays below 60 in red and green.
struct Margins {
  double left, right, top, bottom;
};
Margins lit_margins(const RgbImage& img) {
  int x0 = img.width, x1 = -1, y0 = img.height, y1 = -1;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.at(x, y);
      if (p[0] > 60 || p[1] > 60) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  }
  return {static_cast<double>(x0) / img.width, 1.0 - (x1 + 1.0) / img.width,
          static_cast<double>(y0) / img.height, 1.0 - (y1 + 1.0) / img.height};
}

// HEO (CASI's heo events, e = 0.7): the picture is filled and centred. The bounding-sphere
// framing this replaced left the top quarter of heo000001 empty (a top margin of 0.27 against
// 0.05 at the bottom).
TEST(OrbitsView, FramesHeoTightlyAndCentred) {
  for (const char* event : {"heo000001", "heo000002", "leo000001", "geo000001"}) {
    const std::string regime = std::string(event).substr(0, 3);
    const compute::Conjunction c = compute::conjunction_from_cdm(compute::read_cdm_file(
        (test::source_dir() / "data/events/casi" / regime / (std::string(event) + ".cdm"))
            .string()));
    ViewOptions opt;
    opt.width = 320;
    opt.height = 240;
    const Margins m = lit_margins(render_orbits_view(orbits_input(c), opt).image);
    std::printf("%s: margins left %.3f right %.3f top %.3f bottom %.3f\n", event, m.left, m.right,
                m.top, m.bottom);
    // Filled: the binding side's margins add to at most 16 % (the frame allows 8 %, plus the
    // faint back side of an orbit, which is under the threshold). Centred: opposite margins
    // within 10 % of the side of each other (the faint back side again: heo000002 0.054 and
    // 0.121; the old framing had 0.27 and 0.05 on heo000001).
    EXPECT_LT(std::min(m.left + m.right, m.top + m.bottom), 0.16) << event;
    EXPECT_LT(std::fabs(m.top - m.bottom), 0.1) << event;
    EXPECT_LT(std::fabs(m.left - m.right), 0.1) << event;
    EXPECT_GT(std::min({m.left, m.right, m.top, m.bottom}), 0.0) << event << " touches the edge";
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
