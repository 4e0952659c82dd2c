// Tests of report/image/golden.h: the comparator itself (exact, within and beyond tolerance,
// missing golden, sidecar override), on synthetic images in a scratch folder.
#include "report/image/golden.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/shared.h"

namespace apsis::report {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path root = test::build_dir() / "test-artifacts/golden-selftest";
  Scratch() {
    fs::remove_all(root);
    fs::create_directories(root / "goldens/suite");
  }
  std::string goldens() const { return (root / "goldens").string(); }
  std::string artefacts() const { return (root / "artefacts").string(); }
};

render::RgbImage gradient() {
  render::RgbImage img(100, 50);
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 100; ++x) {
      img.at(x, y)[0] = static_cast<uint8_t>(2 * x);
      img.at(x, y)[1] = static_cast<uint8_t>(4 * y);
      img.at(x, y)[2] = 128;
    }
  return img;
}

TEST(Golden, ExactToleratedFailedMissing) {
  if (std::getenv("APSIS_UPDATE_GOLDEN")) GTEST_SKIP() << "not meaningful while updating goldens";
  Scratch s;
  const render::RgbImage img = gradient();
  // Missing golden: fails and writes the actual picture.
  GoldenResult r =
      compare_with_golden(img, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts());
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(r.missing);
  EXPECT_TRUE(fs::exists(fs::path(s.artefacts()) / "suite/g.actual.png"));
  render::write_png(s.goldens() + "/suite/g.png", img);
  r = compare_with_golden(img, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts());
  EXPECT_TRUE(r.passed && r.exact);
  // 4 of 5000 pixels (0.08 %) off by 10: within 0.1 %.
  render::RgbImage near = img;
  for (int i = 0; i < 4; ++i) near.at(i, 0)[1] += 10;
  r = compare_with_golden(near, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts());
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.max_delta, 10);
  // Every pixel off by 2: under the 3/255 channel threshold.
  render::RgbImage soft = img;
  for (auto& p : soft.pixels) p = static_cast<uint8_t>(std::min(255, p + 2));
  EXPECT_TRUE(compare_with_golden(soft, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts())
                  .passed);
  // ... but not under the plots' 1/255.
  EXPECT_FALSE(
      compare_with_golden(soft, s.goldens(), "suite", "g", plot_tolerance(), s.artefacts()).passed);
  // 10 pixels (0.2 %) off: fails, with actual, expected, diff and metrics written.
  for (int i = 0; i < 10; ++i) near.at(i, 1)[0] = 255;
  r = compare_with_golden(near, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts(), "fp");
  EXPECT_FALSE(r.passed);
  for (const char* f : {"g.actual.png", "g.expected.png", "g.diff.png", "g.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(s.artefacts()) / "suite" / f)) << f;
  }
  EXPECT_NE(r.message.find("g.diff.png"), std::string::npos);
  // A sidecar loosens the tolerance for one image.
  std::ofstream(s.goldens() + "/suite/g.json") << R"({"max_fraction": 0.01, "reason": "test"})";
  EXPECT_TRUE(compare_with_golden(near, s.goldens(), "suite", "g", scene_tolerance(), s.artefacts())
                  .passed);
  // A size change always fails.
  EXPECT_FALSE(compare_with_golden(render::RgbImage(10, 10), s.goldens(), "suite", "g",
                                   scene_tolerance(), s.artefacts())
                   .passed);
}

TEST(Golden, UpdateIsRefusedUnderCi) {
  Scratch s;
  setenv("APSIS_UPDATE_GOLDEN", "1", 1);
  setenv("CI", "1", 1);
  const GoldenResult r =
      compare_with_golden(gradient(), s.goldens(), "suite", "u", scene_tolerance(), s.artefacts());
  unsetenv("APSIS_UPDATE_GOLDEN");
  unsetenv("CI");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(fs::exists(s.goldens() + "/suite/u.png"));
}

}  // namespace
}  // namespace apsis::report
