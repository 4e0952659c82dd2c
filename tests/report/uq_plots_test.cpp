// Tests of report/plot/uq_plots.h: the UQ figures drawn from compute's own results on cases
// with known answers (a normal sample's CDF and bootstrap band, Ishigami's exact Sobol indices,
// a tree fitted to a two-input rule, a linear trend), as goldens, plus checks that do not need
// a picture (the bars are sorted by total effect, a constant sample does not crash).
#include "report/plot/uq_plots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compute/stats/random.h"
#include "compute/uq/cart.h"
#include "compute/uq/empirical.h"
#include "compute/uq/test_functions.h"
#include "tests/support/golden.h"

namespace apsis::report {
namespace {

std::vector<double> normal_sample(int n, uint64_t seed) {
  compute::Xoshiro256pp g(seed);
  const auto& t = compute::ziggurat_tables();
  std::vector<double> v(n);
  for (double& x : v) x = 470 + 4 * compute::standard_normal(g, t);
  return v;
}

TEST(UqPlots, CdfWithBootstrapBandGolden) {
  const std::vector<double> v = normal_sample(2000, 3);
  const Eigen::Map<const Eigen::VectorXd> y(v.data(), static_cast<Eigen::Index>(v.size()));
  compute::BootstrapOptions bo;
  bo.replicates = 300;
  const compute::BootstrapResult b = compute::bootstrap_bands(
      y, compute::cdf_grid(y, 200), compute::paper_percentile_levels(), bo);
  CdfBandPlotData d;
  d.title = "<b>apoapsis altitude</b>";
  d.xlabel = "apoapsis altitude [km]";
  d.values = v;
  d.grid = b.cdf.at;
  d.lo = b.cdf.lower;
  d.hi = b.cdf.upper;
  d.markers = {{b.percentiles.estimate.front(), "0.135 %"},
               {b.percentiles.estimate.back(), "99.865 %"}};
  d.requirement = std::make_pair(460.0, 480.0);
  auto fig = cdf_band_plot(d, 250, 3.0);
  test::expect_golden(fig->image(), "plot", "uq_cdf_band", plot_tolerance());
  HistogramPlotData h;
  h.title = "<b>apoapsis altitude</b>";
  h.xlabel = "apoapsis altitude [km]";
  h.values = v;
  h.requirement = d.requirement;
  auto hist = histogram_plot(h, 250, 3.0);
  test::expect_golden(hist->image(), "plot", "uq_histogram", plot_tolerance());
  // A constant sample draws without dividing by zero.
  h.values.assign(50, 1.0);
  EXPECT_GT(histogram_plot(h, 250, 1.0)->width(), 0);
}

// Issue 11 (MAV page 2): the note counting runs beyond the x range ("<- 6 runs below, down to
// 460 km") was drawn in the axes' upper left, over the vertical label of a percentile marker
// near the left edge, and that marker's label, drawn left of its line, was clipped away. No
// text of the CDF or the histogram may overlap another, for a short and for a long title, and
// the label stays in the frame.
TEST(UqPlots, OffScaleNoteClearsTheOtherLabels) {
  std::vector<double> v = normal_sample(2000, 5);
  for (int i = 0; i < 6; ++i) v.push_back(440 - i);  // six runs far below the drawn range
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (const std::string title :
       {"<b>apoapsis altitude</b>", "<b>propellant remaining at the end of the ascent</b>"}) {
    CdfBandPlotData d;
    d.title = title;
    d.xlabel = "apoapsis altitude [km]";
    d.values = v;
    d.unit = "km";
    d.x_range = std::make_pair(sorted[10], sorted.back());
    // A marker at the left edge of the drawn range, as the 0.135 % percentile was.
    d.markers = {{sorted[10], "0.135 %"}, {sorted[sorted.size() - 3], "99.865 %"}};
    HistogramPlotData h;
    h.title = title;
    h.xlabel = d.xlabel;
    h.values = v;
    h.unit = "km";
    h.x_range = d.x_range;
    h.markers = d.markers;
    std::vector<std::unique_ptr<Figure>> figs;
    figs.push_back(cdf_band_plot(d, 250, 1.0));
    figs.push_back(histogram_plot(h, 250, 1.0));
    for (const auto& fig : figs) {
      const auto& texts = fig->texts();
      bool noted = false;
      for (const DrawnText& t : texts) noted |= t.markup.find("runs below") != std::string::npos;
      EXPECT_TRUE(noted) << title;
      // The marker at the left edge keeps its label inside the frame (left margin 40 pt for the
      // CDF, 44 pt for the histogram): left of its line it was clipped away.
      for (const DrawnText& t : texts) {
        if (t.markup == "0.135 %") {
          EXPECT_GE(t.x0, 40.0) << title;
        }
      }
      for (size_t i = 0; i < texts.size(); ++i)
        for (size_t j = i + 1; j < texts.size(); ++j)
          EXPECT_FALSE(overlaps(texts[i], texts[j])) << "'" << texts[i].markup << "' overlaps '"
                                                     << texts[j].markup << "' (" << title << ")";
    }
  }
}

TEST(UqPlots, SobolBarsOfIshigamiGolden) {
  const compute::ExactIndices e = compute::ishigami_indices(7, 0.1);
  SobolBarsData d;
  d.title = "<b>Ishigami (a = 7, b = 0.1)</b>: exact indices";
  d.names = {"x1", "x2", "x3"};
  d.s = e.S;
  d.st = e.ST;
  for (size_t i = 0; i < 3; ++i) {  // a fixed +-0.03 interval, to show the whiskers
    d.s_lo.push_back(e.S[i] - 0.03);
    d.s_hi.push_back(e.S[i] + 0.03);
    d.st_lo.push_back(e.ST[i] - 0.03);
    d.st_hi.push_back(e.ST[i] + 0.03);
  }
  auto fig = sobol_bars_plot(d, 250, 3.0);
  test::expect_golden(fig->image(), "plot", "uq_sobol_bars_ishigami", plot_tolerance());
}

// The axis stops at 1.5: a sum of S_T of 2.4 and one of 1.7 drew the same bar to the edge, so
// the chart said nothing of the value. Now the cut bar carries its value at the edge: the two
// pictures differ, and a sum below the edge draws as before (no mark).
TEST(UqPlots, SobolBarCutAtTheAxisCarriesItsValue) {
  const auto draw = [](double st) {
    SobolBarsData d;
    d.title = "<b>Sums</b> per output";
    d.names = {"periapsis_alt", "inclination"};
    d.s = {0.9, 0.8};
    d.st = {st, 1.0};
    d.top = 2;
    return sobol_bars_plot(d, 250, 2.0)->image();
  };
  const render::RgbImage a = draw(2.4), b = draw(1.7), c = draw(1.45), e = draw(1.4);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_NE(a.pixels, b.pixels) << "a bar cut at 1.5 must show its value";
  // 1.45 and 1.4 fit on the axis: they differ by the bar's length only, a few columns.
  long differ_ab = 0, differ_ce = 0;
  for (size_t k = 0; k < a.pixels.size(); ++k) {
    differ_ab += a.pixels[k] != b.pixels[k];
    differ_ce += c.pixels[k] != e.pixels[k];
  }
  EXPECT_GT(differ_ab, 20);
  std::printf("pixels changed: 2.4 vs 1.7 %ld, 1.45 vs 1.4 %ld\n", differ_ab, differ_ce);
}

TEST(UqPlots, TreeDiagramGolden) {
  // Behavioural when x0 <= 0.6 and x1 > 0.3: a depth-2 tree finds both splits.
  compute::Xoshiro256pp g(9);
  Eigen::MatrixXd x(2000, 3);
  std::vector<int> y(2000);
  for (int i = 0; i < 2000; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = g.uniform_open();
    y[i] = (x(i, 0) <= 0.6 && x(i, 1) > 0.3) ? 1 : 0;
  }
  compute::CartOptions o;
  o.max_depth = 2;
  o.min_samples_leaf = 20;
  const compute::CartTree t = compute::fit_cart(x, y, 2, o);
  ASSERT_GE(t.nodes.size(), 5u);
  EXPECT_EQ(t.nodes[0].input, 0);
  EXPECT_NEAR(t.nodes[0].threshold, 0.6, 0.02);
  TreeDiagramData d;
  d.title = "<b>Classification tree</b>: x0 \xE2\x89\xA4 0.6 and x1 > 0.3";
  d.max_depth = 2;
  const char* names[] = {"x0", "x1", "x2"};
  for (const compute::CartNode& n : t.nodes) {
    TreeDiagramNode e;
    if (n.input >= 0) {
      char b[64];
      std::snprintf(b, sizeof b, "%s \xE2\x89\xA4 %.3f", names[n.input], n.threshold);
      e.split = b;
    }
    e.n = n.n;
    e.behavioural_fraction = static_cast<double>(n.class_count[1]) / n.n;
    e.left = n.left;
    e.right = n.right;
    d.nodes.push_back(e);
  }
  auto fig = tree_diagram(d, 500, 2.0);
  test::expect_golden(fig->image(), "plot", "uq_tree", plot_tolerance());
}

TEST(UqPlots, TrendLinesGolden) {
  TrendPlotData d;
  d.title = "<b>apoapsis altitude</b> against |att_pitch|";
  d.xlabel = "|att_pitch \xE2\x88\x92 median| [\xC2\xB0]";
  d.ylabel = "apoapsis altitude [km]";
  TrendPlotLine lo{"0.135 %", {}, {}, -40, 474}, mid{"50 %", {}, {}, -8, 475},
      hi{"99.865 %", {}, {}, 30, 476};
  for (int b = 0; b < 10; ++b) {
    const double x = 0.01 + 0.03 * b;
    lo.x.push_back(x);
    lo.q.push_back(474 - 40 * x + 0.5 * std::sin(b));
    mid.x.push_back(x);
    mid.q.push_back(475 - 8 * x);
    hi.x.push_back(x);
    hi.q.push_back(476 + 30 * x - 0.4 * std::cos(b));
  }
  d.lines = {lo, mid, hi};
  d.requirement_lo = 465;
  d.requirement_hi = 482;
  d.solved = std::make_pair(0.0, 0.2);
  d.solved_label = "|att_pitch| \xE2\x89\xA4 0.20\xC2\xB0 meets it";
  auto fig = trend_plot(d, 250, 3.0);
  test::expect_golden(fig->image(), "plot", "uq_trend", plot_tolerance());
}

}  // namespace
}  // namespace apsis::report
