// Tests of report/plot: ticks, number formats, the encounter-plane plot (golden), the orbits
// view's labels.
#include <gtest/gtest.h>

#include <cmath>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "report/plot/axes.h"
#include "report/plot/encounter_plane_plot.h"
#include "report/plot/figure.h"
#include "report/plot/manoeuvre_plots.h"
#include "report/plot/orbits_labels.h"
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
  EXPECT_EQ(tick_labels({-0.5, 0.0, 0.5})[0],
            "\xE2\x88\x92"
            "0.5");  // a real minus sign
  EXPECT_TRUE(nice_ticks(1, 1).empty());
}

TEST(Ticks, NumberFormats) {
  EXPECT_EQ(format_number(2.3811e-4, 3),
            "2.38\xC2\xA0\xC3\x97\xC2\xA0"
            "10\xE2\x81\xBB\xE2\x81\xB4");
  EXPECT_EQ(format_number(2.3811e-4, 3, false), "2.38e-04");
  EXPECT_EQ(format_number(153.08, 4), "153.1");
  EXPECT_EQ(format_number(0.0, 3), "0");
  EXPECT_EQ(format_probability(0.0, -INFINITY), "0");
  EXPECT_EQ(format_probability(0.147, std::log10(0.147)), "0.147");
  // Below the double range the value comes from log10: 10^-456.5 = 3.16 x 10^-457.
  EXPECT_EQ(format_probability(0.0, -456.5),
            "3.16\xC2\xA0\xC3\x97\xC2\xA0"
            "10\xE2\x81\xBB\xE2\x81\xB4\xE2\x81\xB5\xE2\x81\xB7");
  EXPECT_EQ(format_probability(0.0, -3.4e12),
            "< 10\xE2\x81\xBB\xE2\x81\xB9\xE2\x81\xB9\xE2\x81\xB9");
  EXPECT_EQ(format_number(NAN), "n/a");
}

// No two texts of a figure overlap, and every text lies on the canvas (nothing cut).
void expect_texts_readable(const Figure& fig) {
  const auto& t = fig.texts();
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(t[i].x0, 0) << t[i].markup;
    EXPECT_GE(t[i].y0, 0) << t[i].markup;
    EXPECT_LE(t[i].x1, fig.width()) << t[i].markup;
    EXPECT_LE(t[i].y1, fig.height()) << t[i].markup;
    for (size_t j = i + 1; j < t.size(); ++j) {
      EXPECT_FALSE(overlaps(t[i], t[j], 0.5))
          << "'" << t[i].markup << "' and '" << t[j].markup << "'";
    }
  }
}

EncounterPlaneData plane_of(const std::string& cdm) {
  const auto c =
      compute::conjunction_from_cdm(compute::read_cdm_file((test::source_dir() / cdm).string()));
  const auto e = compute::make_encounter(c);
  return EncounterPlaneData{e.plane.miss, e.cov_plane_used, c.hbr_m};
}

bool has_text(const Figure& fig, const std::string& part) {
  for (const auto& t : fig.texts()) {
    if (t.markup.find(part) != std::string::npos) return true;
  }
  return false;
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
  expect_texts_readable(*fig);
}

TEST(EncounterPlanePlot, LocatorRingIsSaidNotToScale) {
  // The default event's 20 m disk is under 2 pt on its 2.6 km wide axes: a 4 pt ring marks it,
  // and the legend must not present the ring as the disk's size. Its 153 m miss is visible: no
  // inset.
  EncounterPlaneLayout l;
  auto fig = encounter_plane_plot(plane_of("data/events/default.cdm"), 250, 1.0, &l);
  EXPECT_FALSE(l.disk_to_scale);
  EXPECT_FALSE(l.inset);
  EXPECT_TRUE(has_text(*fig, "R = 20.0 m (ring not to scale)"));
}

TEST(EncounterPlanePlot, ElongatedCovarianceGetsAnInset) {
  // CASI leo000000 and meo000003: covariances hundreds of km long against a miss of a few km at
  // most: on the main axes disk, miss and both objects fall within a few points of each other.
  for (const char* cdm :
       {"data/events/casi/leo/leo000000.cdm", "data/events/casi/meo/meo000003.cdm"}) {
    SCOPED_TRACE(cdm);
    const EncounterPlaneData d = plane_of(cdm);
    EncounterPlaneLayout l;
    auto fig = encounter_plane_plot(d, 250, 1.0, &l);
    EXPECT_TRUE(l.km);
    ASSERT_TRUE(l.inset);
    // The inset lies inside the main axes and shows the pair at least 15 pt across.
    EXPECT_GE(l.inset_x, l.axes_x);
    EXPECT_GE(l.inset_y, l.axes_y);
    EXPECT_LE(l.inset_x + l.inset_w, l.axes_x + l.axes_w);
    EXPECT_LE(l.inset_y + l.inset_w, l.axes_y + l.axes_h);
    const double inset_scale = l.inset_disk_radius_pt / (d.hbr_m * 1e-3);  // [pt per km]
    EXPECT_GE(std::max(d.miss.norm() * 1e-3 * inset_scale, 2 * l.inset_disk_radius_pt), 15.0);
    EXPECT_GT(l.inset_scale_bar_m, 0);
    expect_texts_readable(*fig);
  }
}

TEST(EncounterPlanePlot, ElongatedGolden) {
  auto fig = encounter_plane_plot(plane_of("data/events/casi/leo/leo000000.cdm"), 250, 2.0);
  test::expect_golden(fig->image(), "plot", "encounter_plane_leo000000", plot_tolerance());
}

TEST(EncounterPlanePlot, TickLabelsNeverRunTogether) {
  // meo000001 printed "-15000-10000" when ticks were chosen by count alone: now kilometres, and
  // as many ticks as the labels' measured widths allow; the rotated y title stays on the canvas.
  for (const char* cdm :
       {"data/events/casi/meo/meo000001.cdm", "data/events/casi/leo/leo000001.cdm",
        "data/events/casi/meo/meo000000.cdm", "data/events/default.cdm"}) {
    SCOPED_TRACE(cdm);
    for (const double width : {250.0, 220.0}) {
      auto fig = encounter_plane_plot(plane_of(cdm), width, 1.0);
      expect_texts_readable(*fig);
    }
  }
}

// Issue 11 (MAV page 4): "initial attitude knowledge error about cross-range axis [deg]" ran
// off the right of a 250 pt filtering plot, losing its unit. An axis label shrinks to the
// figure and stays inside it.
TEST(Axes, LongAxisLabelStaysInTheFigure) {
  Figure fig(250, 180, 1.0);
  Axes ax(fig, Rect{40, 16, 200, 124});
  ax.set_limits(-0.4, 0.4, 0, 1);
  const std::string label = "initial attitude knowledge error about cross-range axis [\xC2\xB0]";
  ax.draw_frame(label, "cumulative fraction [\xE2\x88\x92]");
  bool found = false;
  for (const DrawnText& t : fig.texts()) {
    if (t.markup != label) continue;
    found = true;
    EXPECT_GE(t.x0, 0.0);
    EXPECT_LE(t.x1, fig.width());
  }
  EXPECT_TRUE(found);
}

TEST(EscapeMarkup, NamesShowAsWritten) {
  EXPECT_EQ(escape_markup("R&D <SAT> 'x'"), "R&amp;D &lt;SAT&gt; &apos;x&apos;");
  EXPECT_EQ(escape_markup("SAT\xe9LITE"), "SAT\xef\xbf\xbdLITE");  // Latin-1 e-acute -> U+FFFD
  EXPECT_EQ(escape_markup("plain"), "plain");
}

// The labels of the orbits view (the briefing's figure and `apsis render`'s PNG): the title,
// the three legend rows (primary, secondary, TCA marker), the TCA time and the note, escaped,
// inside the canvas and never on top of each other, wherever the marker is.
TEST(OrbitsLabels, TitleAndLegendNeitherOverlapNorLeave) {
  for (const auto& [tx, ty] : {std::pair{20.0, 20.0}, {300.0, 12.0}, {600.0, 470.0}}) {
    render::ViewResult view;
    view.image = render::RgbImage(640, 480);
    view.tca_x = tx;
    view.tca_y = ty;
    compute::Epoch tca;
    const LabelledView fig = label_orbits_view(view, {"R&D <1> and B", "R&D <1>", "B", tca});
    EXPECT_EQ(fig.image.width, 640);
    EXPECT_EQ(fig.image.height, 480);
    ASSERT_EQ(fig.texts.size(), 6u);  // title, 3 legend rows, TCA, note
    EXPECT_EQ(fig.texts[0].markup, "R&amp;D &lt;1&gt; and B");
    EXPECT_EQ(fig.texts[1].markup, "R&amp;D &lt;1&gt; (primary)");
    EXPECT_EQ(fig.texts[3].markup, "closest approach (TCA)");
    EXPECT_LT(fig.texts[0].y1, fig.texts[1].y0) << "the title is above the legend";
    for (size_t i = 0; i < fig.texts.size(); ++i) {
      const DrawnText& t = fig.texts[i];
      EXPECT_GE(t.x0, 0) << t.markup;
      EXPECT_GE(t.y0, 0) << t.markup;
      EXPECT_LE(t.x1, fig.width_pt) << t.markup;
      EXPECT_LE(t.y1, fig.height_pt) << t.markup;
      for (size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(overlaps(t, fig.texts[j])) << t.markup << " on " << fig.texts[j].markup
                                                << " (marker at " << tx << ", " << ty << ")";
      }
    }
  }
  // No title: the legend starts at the top, as in the briefing.
  render::ViewResult view;
  view.image = render::RgbImage(400, 400);
  const LabelledView plain = label_orbits_view(view, {"", "A", "B", compute::Epoch{}});
  ASSERT_EQ(plain.texts.size(), 5u);
  EXPECT_EQ(plain.texts[0].markup, "A (primary)");
  EXPECT_LT(plain.texts[0].y0, 12);
}

// The curve under the trade-space maps names the recommended burn's delta-v as the table beside
// it does (3 significant digits): the TERRA briefing's title said "-5 mm/s" for a 5.48 mm/s burn.
TEST(ManoeuvrePlot, CurveTitleGivesTheBurnsDeltaVAsTheTable) {
  ManoeuvrePlotData d;
  d.lead_h = {0.5, 1.0, 2.0, 4.0};
  d.dv_mps = {-0.0548, -0.00548, 0.00548, 0.0548};
  d.pc = Eigen::MatrixXd::Constant(4, 4, 1e-4);
  d.pc(1, 2) = 5e-6;
  d.pc_box = d.pc;
  d.miss_m = Eigen::MatrixXd::Constant(4, 4, 100.0);
  d.period_h = 1.6;
  d.recommended_lead = 2;
  d.recommended_dv = 1;
  const auto fig = manoeuvre_trade_plot(d);
  bool found = false;
  for (const auto& t : fig->texts()) {
    if (t.markup.find("against lead time") == std::string::npos) continue;
    found = true;
    EXPECT_NE(t.markup.find("\xCE\x94v = \xE2\x88\x92"
                            "5.48 mm/s (the recommended burn)"),
              std::string::npos)
        << t.markup;
  }
  EXPECT_TRUE(found) << "no curve title drawn";
  // No burn needed (TROPICS): not "no feasible burn", and the curve of the smallest burn.
  d.recommended_lead.reset();
  d.recommended_dv.reset();
  d.burn_needed = false;
  const auto clear = manoeuvre_trade_plot(d);
  found = false;
  for (const auto& t : clear->texts()) {
    if (t.markup.find("against lead time") == std::string::npos) continue;
    found = true;
    EXPECT_NE(t.markup.find("5.48 mm/s (the grid's smallest burn: none is needed)"),
              std::string::npos)
        << t.markup;
  }
  EXPECT_TRUE(found) << "no curve title drawn";
}

}  // namespace
}  // namespace apsis::report
