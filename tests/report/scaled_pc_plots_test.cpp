// Tests of the scaled-Pc figures: marching squares against a closed form, log ticks, and the
// Kp-Ks map, Pc-vs-K curves, KS plot and history (goldens), drawn from compute's own results
// for the spec's case A and for the bundled CASI series.
#include "report/plot/scaled_pc_plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "compute/ccsds/cdm_reader.h"
#include "compute/history/event_history.h"
#include "compute/realism/realistic_box.h"
#include "compute/scaling/kp_ks_map.h"
#include "report/brief/scaled_pc_figures.h"
#include "report/plot/colormap.h"
#include "report/plot/contour.h"
#include "report/plot/ticks.h"
#include "tests/support/golden.h"
#include "tests/support/scaling_cases.h"

namespace apsis::report {
namespace {

namespace fs = std::filesystem;

TEST(Contour, CircleOfRadiusTwo) {
  // z = x^2 + y^2 on [-3, 3]^2: the level 4 is the circle of radius 2, one closed line; linear
  // interpolation on a 61-node grid puts every point within 0.01 of it.
  std::vector<double> x;
  for (int i = 0; i <= 60; ++i) x.push_back(-3 + 0.1 * i);
  Eigen::MatrixXd z(61, 61);
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j) z(i, j) = x[j] * x[j] + x[i] * x[i];
  const auto lines = contour_lines(z, x, x, 4.0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_GT(lines[0].size(), 100u);
  EXPECT_LT((lines[0].front() - lines[0].back()).norm(), 1e-12);  // closed
  for (const auto& p : lines[0]) EXPECT_NEAR(p.norm(), 2.0, 0.01);
  // A level outside the field: nothing; two separate bumps: two lines.
  EXPECT_TRUE(contour_lines(z, x, x, 100.0).empty());
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j)
      z(i, j) = std::exp(-((x[j] - 1.5) * (x[j] - 1.5) + x[i] * x[i]) * 4) +
                std::exp(-((x[j] + 1.5) * (x[j] + 1.5) + x[i] * x[i]) * 4);
  EXPECT_EQ(contour_lines(z, x, x, 0.5).size(), 2u);
}

TEST(Ticks, LogAxes) {
  EXPECT_EQ(log_ticks(0.1, 10), (std::vector<double>{0.1, 1, 10}));  // three decades: no 2, 5
  EXPECT_EQ(log_ticks(0.5, 20), (std::vector<double>{0.5, 1, 2, 5, 10, 20}));
  EXPECT_EQ(log_ticks(1e-8, 1e-2).size(), 7u);
  const auto plain = log_tick_labels({0.001, 0.1, 1, 10, 1000});
  EXPECT_EQ(plain, (std::vector<std::string>{"0.001", "0.1", "1", "10", "1000"}));
  // One notation an axis (issue 11: the history plot read "0.001, 10^-4, 10^-5"): a tick beyond
  // [0.001, 1000] puts every label in powers of ten.
  const auto l = log_tick_labels({0.001, 1e-4, 1e-5});
  EXPECT_EQ(l[0], "10\xE2\x81\xBB\xC2\xB3");
  EXPECT_EQ(l[1], "10\xE2\x81\xBB\xE2\x81\xB4");
  EXPECT_EQ(l[2], "10\xE2\x81\xBB\xE2\x81\xB5");
  const auto d = log_tick_labels({100, 1000, 1e4, 1e5});
  EXPECT_EQ(d[0], "10\xC2\xB2");
  EXPECT_EQ(d[1], "10\xC2\xB3");
  EXPECT_EQ(log_tick_labels({2e-4, 1e-3})[0],
            "2\xC3\x97"
            "10\xE2\x81\xBB\xE2\x81\xB4");
}

TEST(Colormap, ViridisEnds) {
  // matplotlib's first and last entries.
  EXPECT_NEAR(viridis(0).r, 0.267004, 1e-6);
  EXPECT_NEAR(viridis(1).g, 0.906157, 1e-6);
  EXPECT_NEAR(viridis(1).b, 0.143936, 1e-6);
  // Lightness rises monotonically (it prints in grey): Rec. 709 luma on 256 steps.
  double last = -1;
  for (int i = 0; i <= 255; ++i) {
    const Color c = viridis(i / 255.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last) << i;
    last = y;
  }
}

compute::KpKsMap case_a_map() {
  // Spec case A (tests/support/scaling_cases.h) with a box around (1, 1).
  compute::KpKsMapOptions o;
  o.box = compute::RealisticBox{0.8, 1.6, 0.7, 2.0};
  return compute::kp_ks_map(test::scaling_case_a(), o);
}

TEST(ScaledPcPlots, KpKsMapCaseAGolden) {
  const auto m = case_a_map();
  auto fig = kp_ks_map_figure(m, 1e-7, 1e-4, 260, 2.0);
  test::expect_golden(fig->image(), "plot", "kp_ks_map_case_a", plot_tolerance());
}

TEST(ScaledPcPlots, CurvesCaseAGolden) {
  auto fig = pc_curves_figure(case_a_map(), 1e-7, 1e-4, 260, 2.0);
  test::expect_golden(fig->image(), "plot", "pc_curves_case_a", plot_tolerance());
}

std::vector<compute::Conjunction> bundled_series() {
  std::vector<std::string> files;
  for (const auto& f :
       fs::directory_iterator(test::source_dir() / "data/events/casi/series-leo/leo000000")) {
    files.push_back(f.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<compute::Conjunction> out;
  for (const auto& f : files)
    out.push_back(compute::conjunction_from_cdm(compute::read_cdm_file(f)));
  return out;
}

TEST(ScaledPcPlots, KsAndHistoryOfTheBundledSeriesGolden) {
  const auto series = bundled_series();
  ASSERT_EQ(series.size(), 19u);
  const auto box = compute::realistic_box_from_series(series);
  ASSERT_TRUE(box.secondary.has_value());
  auto ks = ks_figure(*box.secondary, 260, 2.0);
  test::expect_golden(ks->image(), "plot", "ks_series_leo", plot_tolerance());
  compute::HistoryOptions ho;
  ho.box = box.box;
  const auto events = compute::group_into_events(series, ho);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].entries.size(), 19u);
  auto h = history_figure(events[0], 1e-7, 1e-4, 260, 2.0);
  test::expect_golden(h->image(), "plot", "history_series_leo", plot_tolerance());
}

// No two texts of a figure overlap, and every text lies on the canvas.
void expect_texts_readable(const Figure& fig) {
  const auto& t = fig.texts();
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(t[i].x0, 0) << t[i].markup;
    EXPECT_LE(t[i].x1, fig.width()) << t[i].markup;
    EXPECT_LE(t[i].y1, fig.height()) << t[i].markup;
    for (size_t j = i + 1; j < t.size(); ++j) {
      EXPECT_FALSE(overlaps(t[i], t[j], 0.5))
          << "'" << t[i].markup << "' and '" << t[j].markup << "'";
    }
  }
}

bool has_text(const Figure& fig, const std::string& part) {
  for (const auto& t : fig.texts()) {
    if (t.markup.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(ScaledPcPlots, CurveStylesStayApart) {
  // Three curves: pairwise different dash patterns (they differ in grey) and hues at least
  // 0.3 apart in RGB (they differ in colour); none is the thresholds' red or orange.
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = i + 1; j < 3; ++j) {
      const auto a = pc_curve_style(i), b = pc_curve_style(j);
      EXPECT_NE(a.dash, b.dash);
      const Color ca = hex(a.color), cb = hex(b.color);
      EXPECT_GT(std::hypot(ca.r - cb.r, ca.g - cb.g, ca.b - cb.b), 0.3)
          << a.color << " " << b.color;
    }
    EXPECT_STRNE(pc_curve_style(i).color, "#d62728");
    EXPECT_STRNE(pc_curve_style(i).color, "#e69f00");
  }
}

PcCurvesData synthetic_curves(double peak) {
  // Pc(K) = peak * K^2 exp(1 - K^2) / ... : a bump with its maximum `peak` at K = 1.
  PcCurvesData d;
  for (int c = 0; c < 3; ++c) {
    PcCurve pc;
    pc.label = "curve " + std::to_string(c);
    for (int i = 0; i <= 80; ++i) {
      const double k = std::pow(10.0, -1.0 + 2.0 * i / 80), q = k * (1 + 0.3 * c);
      pc.k.push_back(k);
      pc.pc.push_back(peak * q * q * std::exp(1 - q * q));
    }
    d.curves.push_back(pc);
  }
  return d;
}

TEST(ScaledPcPlots, CurvesFitTinyPc) {
  // Pc near 1e-12: the Pc axis follows the curves (decades 10^-15 to 10^-11), and the legend
  // says the thresholds lie above it.
  auto fig = pc_scale_curves_plot(synthetic_curves(1e-12), 260, 1.0);
  EXPECT_TRUE(has_text(*fig, "10\xE2\x81\xBB\xC2\xB9\xC2\xB9"));  // 10^-11
  for (const auto& t : fig->texts())
    EXPECT_NE(t.markup, "10\xE2\x81\xBB\xE2\x81\xB4");  // no 10^-4 tick
  EXPECT_TRUE(has_text(*fig, "(above the plot)"));
  expect_texts_readable(*fig);
}

TEST(ScaledPcPlots, KStarBeyondTheRangeIsNoted) {
  PcCurvesData d = synthetic_curves(1e-5);
  d.curves[0].k_star = 0.05;
  d.curves[0].pc_max = 1e-5;
  d.curves[2].k_star = 20;
  d.curves[2].pc_max = 1e-5;
  auto fig = pc_scale_curves_plot(d, 260, 1.0);
  EXPECT_TRUE(has_text(*fig, "\xE2\x86\x90 K* = 0.05"));
  EXPECT_TRUE(has_text(*fig, "K* = 20 \xE2\x86\x92"));
  expect_texts_readable(*fig);
}

TEST(ScaledPcPlots, TextsOfTheCaseAFiguresAreReadable) {
  const auto m = case_a_map();
  expect_texts_readable(*kp_ks_map_figure(m, 1e-7, 1e-4, 260, 1.0));
  expect_texts_readable(*pc_curves_figure(m, 1e-7, 1e-4, 260, 1.0));
  expect_texts_readable(*pc_curves_figure(m, 1e-7, 1e-4, 250, 1.0));
}

TEST(ScaledPcPlots, HistoryReadsInDaysBeforeTca) {
  // Positive days, TCA (0) on the right; red and yellow have a swatch each.
  HistoryPlotData d;
  for (int i = 0; i < 8; ++i) {
    d.days_to_tca.push_back(7 - i);
    d.pc.push_back(1e-6 * (1 + i));
    d.miss_m.push_back(1000 - 100 * i);
    d.sigma_m.push_back(500 - 40 * i);
  }
  auto fig = history_plot(d, 250, 1.0);
  EXPECT_TRUE(has_text(*fig, "days before TCA"));
  EXPECT_TRUE(has_text(*fig, "red 1.0"));
  EXPECT_TRUE(has_text(*fig, "yellow 1.0"));
  double x_of_0 = -1, x_of_6 = -1;
  for (const auto& t : fig->texts()) {
    if (t.y0 > fig->height() * 0.5) {  // lower panel's tick labels and below: no minus
      EXPECT_EQ(t.markup.find("\xE2\x88\x92"), std::string::npos) << t.markup;
    }
    if (t.markup == "0") x_of_0 = t.x0;
    if (t.markup == "6") x_of_6 = t.x0;
  }
  EXPECT_GT(x_of_0, x_of_6);  // TCA on the right
  expect_texts_readable(*fig);
}

}  // namespace
}  // namespace apsis::report
