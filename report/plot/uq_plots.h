// report/plot/uq_plots.h: the figures of a Monte Carlo uncertainty study: CDFs with bootstrap
// bands, histograms, Monte Carlo filtering CDFs (behavioural vs not), Sobol bar charts (S beside
// ST with intervals), a classification tree diagram and the percentile trend plot with a
// requirement solve. Plain data in, a Figure out; colours from viridis so pages print in grey.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "report/plot/figure.h"

namespace apsis::report {

struct CdfBandPlotData {
  std::string title;                 // Pango markup
  std::string xlabel;                // with its unit: "periapsis altitude [km]"
  std::vector<double> values;        // the sample (any order)
  std::vector<double> grid, lo, hi;  // bootstrap band on a grid (clipped to [0, 1]); may be empty
  std::string band_label =
      "bootstrap \xC2\xB1"
      "3\xCF\x83";
  std::vector<std::pair<double, std::string>> markers;   // vertical lines, e.g. (P0.135, "0.135 %")
  std::optional<std::pair<double, double>> requirement;  // shaded band [lo, hi]
  // The x range drawn (e.g. that of the nominal runs); values beyond it are counted in a note
  // ("19 runs off scale, down to -812 km") rather than stretching the axis. Empty: all values.
  std::optional<std::pair<double, double>> x_range;
  std::string unit;  // for that note
};
std::unique_ptr<Figure> cdf_band_plot(const CdfBandPlotData& d, double width_pt = 250,
                                      double scale = 4.0);

struct HistogramPlotData {
  std::string title, xlabel;
  std::vector<double> values;
  int bins = 40;
  std::optional<std::pair<double, double>> requirement;
  std::vector<std::pair<double, std::string>> markers;
  std::optional<std::pair<double, double>> x_range;  // as CdfBandPlotData::x_range
  std::string unit;
};
std::unique_ptr<Figure> histogram_plot(const HistogramPlotData& d, double width_pt = 250,
                                       double scale = 4.0);

struct FilteringCdfData {
  std::string title, xlabel;
  std::vector<double> behavioural, non_behavioural;  // the input's values in each class
  double d = 0, p = 1;                               // the KS statistic and its p-value
};
std::unique_ptr<Figure> filtering_cdf_plot(const FilteringCdfData& d, double width_pt = 250,
                                           double scale = 4.0);

struct SobolBarsData {
  std::string title;
  std::vector<std::string> names;                       // inputs
  std::vector<double> s, s_lo, s_hi, st, st_lo, st_hi;  // indices and their intervals [-]
  int top = 10;  // the inputs with the largest ST; the rest are summed in one line of text
  // Axis limit [-]: an index lies in [0, 1], so 1.5 leaves room for noise; a chart of sums of
  // S_T (up to k) sets +inf so the axis reaches the largest bar. Bars cut at the limit carry
  // their value at the edge.
  double axis_max = 1.5;
};
std::unique_ptr<Figure> sobol_bars_plot(const SobolBarsData& d, double width_pt = 250,
                                        double scale = 4.0);

struct TreeDiagramNode {
  std::string split;  // "att_pitch \xE2\x89\xA4 0.21\xC2\xB0" for inner nodes, empty for leaves
  int n = 0;          // samples in the node
  double behavioural_fraction = 0;  // share of the class of interest [-]
  int left = -1, right = -1;        // children (left = condition true)
};
struct TreeDiagramData {
  std::string title;
  std::string class_name = "behavioural";  // what behavioural_fraction counts
  std::vector<TreeDiagramNode> nodes;      // nodes[0] is the root
  int max_depth = 3;                       // deeper nodes are not drawn
};
std::unique_ptr<Figure> tree_diagram(const TreeDiagramData& d, double width_pt = 500,
                                     double scale = 4.0);

struct TrendPlotLine {
  std::string label;                // "99.865 %"
  std::vector<double> x, q;         // bin representatives and the bin percentiles
  double slope = 0, intercept = 0;  // the fitted line q = intercept + slope x
};
struct TrendPlotData {
  std::string title, xlabel, ylabel;
  std::vector<double> scatter_x, scatter_y;  // the sample (drawn faint), may be empty
  std::vector<TrendPlotLine> lines;
  std::optional<double> requirement_lo, requirement_hi;  // horizontal limits
  std::optional<std::pair<double, double>> solved;       // input interval meeting them
  std::string solved_label;
};
std::unique_ptr<Figure> trend_plot(const TrendPlotData& d, double width_pt = 250,
                                   double scale = 4.0);

}  // namespace apsis::report
