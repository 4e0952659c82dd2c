// report/plot/scaled_pc_plots.h: the figures of scaled Pc and covariance realism: the Kp-Ks map
// (log10 Pc over both scale factors, viridis, threshold contours, dilution boundaries, the
// realistic box), the 1-D Pc-versus-K curves, and the KS plot of M^2/k^2 against chi-square(3).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "report/plot/figure.h"

namespace apsis::report {

struct ScaledPcMapData {
  std::vector<double> kp, ks;         // grid axes, increasing, evenly spaced in their own scale [-]
  bool log_kp = true, log_ks = true;  // log10 spacing (else linear)
  Eigen::MatrixXd pc;                 // Pc at (kp[j], ks[i]) in row i, column j [-]
  // g_p + g_s = dln Pc/dln Kp + dln Pc/dln Ks at the nodes: its zero line is the D2 boundary
  // (combined dilution where negative). Empty: not drawn.
  Eigen::MatrixXd dilution_sum;
  // The ridges Ks*(Kp) and Kp*(Ks) (D1 boundaries) as (kp, ks) polylines; empty: not drawn.
  std::vector<Eigen::Vector2d> ridge_ks_of_kp, ridge_kp_of_ks;
  double yellow = 1e-7, red = 1e-4;          // contour levels [-]
  std::optional<std::array<double, 4>> box;  // realistic box kp_lo, kp_hi, ks_lo, ks_hi [-]
  std::optional<Eigen::Vector2d> box_max;    // (kp, ks) of the box maximum
  std::optional<double> k_star;              // combined maximiser, drawn at (K*, K*)
};

// A figure `width_pt` wide; the map is square, a colour bar on its right, the legend below.
std::unique_ptr<Figure> scaled_pc_map_plot(const ScaledPcMapData& d, double width_pt = 260,
                                           double scale = 4.0);

struct PcCurve {
  std::string label;  // Pango markup
  std::vector<double> k, pc;
  // The maximum, marked on the curve; a K* outside the curve's K range is noted at the edge it
  // lies beyond ("K* = 0.05" and an arrow).
  std::optional<double> k_star, pc_max;
  const char* color = "#21918c";  // used when PcCurvesData::own_styles is false
  bool dashed = false;
};

struct PcCurvesData {
  std::vector<PcCurve> curves;
  double yellow = 1e-7, red = 1e-4;  // drawn as horizontal lines [-]
  // The plot styles the curves by their order (Okabe-Ito blue solid, reddish purple dashed,
  // bluish green dotted, ...): hues and dash patterns that stay apart in colour and in grey.
  // False: each curve's own color and dashed.
  bool own_styles = true;
};

// The style of the i-th curve when the plot chooses: a colour and a dash pattern [pt].
struct CurveStyle {
  const char* color;
  std::vector<double> dash;  // empty: solid
};
CurveStyle pc_curve_style(size_t i);

// Pc against the scale factor, both axes logarithmic; the Pc axis in decades, fitted to the
// curves (from the highest down four decades) and widened to a threshold within a decade of it.
std::unique_ptr<Figure> pc_scale_curves_plot(const PcCurvesData& d, double width_pt = 260,
                                             double scale = 4.0);

struct KsPlotData {
  std::vector<double> m2;  // the unscaled squared Mahalanobis distances [-]
  int nu = 3;              // chi-square degrees of freedom
  double d_crit = 0;       // the KS acceptance half-width at the test's alpha
  double alpha = 0.05;
  // Scale factors to draw the empirical CDF of m2/k^2 for, with their names ("k = 1", ...).
  std::vector<std::pair<std::string, double>> ks;
};

// Empirical CDFs of M^2/k^2 (steps) over the chi-square(nu) CDF and its +-d_crit band.
std::unique_ptr<Figure> ks_plot(const KsPlotData& d, double width_pt = 260, double scale = 4.0);

struct HistoryPlotData {
  std::vector<double> days_to_tca;  // per CDM, decreasing as TCA approaches [d]
  std::vector<double> pc;           // nominal Pc [-]
  std::vector<double> pc_box_max;   // the realistic box's maximum (empty: none) [-]
  std::vector<double> miss_m;       // [m]
  std::vector<double> sigma_m;      // covariance size: sqrt of the plane's major eigenvalue [m]
  double yellow = 1e-7, red = 1e-4;
};

// Two panels over days before TCA (positive, TCA on the right): Pc with the thresholds; miss
// distance and covariance size.
std::unique_ptr<Figure> history_plot(const HistoryPlotData& d, double width_pt = 260,
                                     double scale = 4.0);

// A sparkline of the nominal Pc (and the box maximum when known) over days before TCA with the
// yellow and red thresholds: one short panel, for the first page (d.miss_m and d.sigma_m are not
// drawn). `title` is Pango markup (escape what comes from an input).
std::unique_ptr<Figure> pc_trend_sparkline(const HistoryPlotData& d, const std::string& title,
                                           double width_pt = 500, double scale = 4.0);

}  // namespace apsis::report
