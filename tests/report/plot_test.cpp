// Tests of report/plot: ticks, number formats, the encounter-plane plot (golden).
#include <gtest/gtest.h>

#include <cmath>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "report/plot/encounter_plane_plot.h"
#include "report/plot/ticks.h"
#include "tests/support/golden.h"

namespace apsis::report {
namespace {

TEST(Ticks, NiceNumbers) {
  EXPECT_EQ(nice_ticks(0, 10, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-1234, 1234, 6), (std::vector<double>{-1000, -500, 0, 500, 1000}));
  const auto t = nice_ticks(0.1, 0.7, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(tick_labels(t).front(), "0.1");
  EXPECT_EQ(tick_labels(t).size(), 7u);
  EXPECT_EQ(tick_labels({-0.5, 0.0, 0.5})[0], "\xE2\x88\x92" "0.5");  // a real minus sign
  EXPECT_TRUE(nice_ticks(1, 1).empty());
}

TEST(Ticks, NumberFormats) {
  EXPECT_EQ(format_number(2.3811e-4, 3), "2.38 \xC3\x97 10\xE2\x81\xBB\xE2\x81\xB4");
  EXPECT_EQ(format_number(2.3811e-4, 3, false), "2.38e-04");
  EXPECT_EQ(format_number(153.08, 4), "153.1");
  EXPECT_EQ(format_number(0.0, 3), "0");
  EXPECT_EQ(format_probability(0.0, -INFINITY), "0");
  EXPECT_EQ(format_probability(0.147, std::log10(0.147)), "0.147");
  // Below the double range the value comes from log10: 10^-456.5 = 3.16 x 10^-457.
  EXPECT_EQ(format_probability(0.0, -456.5),
            "3.16 \xC3\x97 10\xE2\x81\xBB\xE2\x81\xB4\xE2\x81\xB5\xE2\x81\xB7");
  EXPECT_EQ(format_probability(0.0, -3.4e12), "< 10\xE2\x81\xBB\xE2\x81\xB9\xE2\x81\xB9\xE2\x81\xB9");
  EXPECT_EQ(format_number(NAN), "n/a");
}

TEST(EncounterPlanePlot, DefaultEventGolden) {
  const auto c = compute::conjunction_from_cdm(
      compute::read_cdm_file((test::source_dir() / "data/events/default.cdm").string()));
  const auto e = compute::make_encounter(c);
  EncounterPlaneData d{e.plane.miss, e.cov_plane_used, c.hbr_m};
  auto fig = encounter_plane_plot(d, 250, 2.0);
  const render::RgbImage img = fig->image();
  EXPECT_EQ(img.width, 500);
  // Drawing twice gives the same pixels.
  EXPECT_EQ(encounter_plane_plot(d, 250, 2.0)->image().pixels, img.pixels);
  test::expect_golden(img, "plot", "encounter_plane_default", plot_tolerance());
}

}  // namespace
}  // namespace apsis::report
