#include "report/plot/scaled_pc_plots.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

#include "report/plot/axes.h"
#include "report/plot/colormap.h"
#include "report/plot/contour.h"
#include "report/plot/heat_map.h"
#include "report/plot/ticks.h"

namespace apsis::report {

namespace {
const Color kInk{0.13, 0.13, 0.16, 1};
const Color kWhite{1, 1, 1, 1};
const Color kHalo{0.05, 0.05, 0.08, 0.55};
const Color kBox = {0.84, 0.15, 0.16, 1};  // #d62728: the realistic box, readable on viridis

// A line drawn twice, dark and wide under light and narrow, so that it reads on the whole
// colour map (dark purple to yellow).
void haloed(Axes& ax, const std::vector<Eigen::Vector2d>& pts, const Color& c, double w,
            bool dashed, Color halo = kHalo) {
  ax.polyline(pts, halo, w + 1.2, dashed);
  ax.polyline(pts, c, w, dashed);
}

}  // namespace

std::unique_ptr<Figure> scaled_pc_map_plot(const ScaledPcMapData& d, double width, double scale) {
  const long ny = d.pc.rows(), nx = d.pc.cols();
  // log10 Pc, and its colour range: from the map's top decade down at most 8 decades (the
  // decisions live within a few decades of the maximum; deeper values share the bottom colour).
  Eigen::MatrixXd lg(ny, nx);
  double hi = -std::numeric_limits<double>::infinity();
  double lo = std::numeric_limits<double>::infinity();
  for (long i = 0; i < ny; ++i) {
    for (long j = 0; j < nx; ++j) {
      const double p = d.pc(i, j);
      lg(i, j) = p > 0 ? std::log10(p) : -400;
      hi = std::max(hi, lg(i, j));
      lo = std::min(lo, lg(i, j));
    }
  }
  const double c_hi = std::ceil(hi + 1e-9);
  double c_lo = std::floor(lo);
  const bool clipped = c_lo < c_hi - 8;
  if (clipped) c_lo = c_hi - 8;
  if (c_lo >= c_hi) c_lo = c_hi - 1;

  std::vector<LegendEntry> legend = {
      // The contours are white lines on a dark halo; their swatches are drawn the same way.
      {LegendEntry::Kind::line,
       "Pc = " + format_number(d.red, 2) + " (red)",
       kWhite,
       {},
       false,
       {},
       kHalo},
      {LegendEntry::Kind::line,
       "Pc = " + format_number(d.yellow, 2) + " (yellow)",
       kWhite,
       {},
       true,
       {},
       kHalo},
      {LegendEntry::Kind::marker, "nominal (1, 1)", kInk, kWhite}};
  if (d.dilution_sum.size() > 0) {
    legend.push_back({LegendEntry::Kind::line, "D2 boundary (both diluted)", kInk});
  }
  if (!d.ridge_ks_of_kp.empty() || !d.ridge_kp_of_ks.empty()) {
    legend.push_back({LegendEntry::Kind::line, "ridges: D1 boundaries", kInk, {}, true});
  }
  if (d.box) legend.push_back({LegendEntry::Kind::patch, "realistic box", kBox, Color{0, 0, 0, 0}});
  if (d.box_max) legend.push_back({LegendEntry::Kind::marker, "box maximum", kInk, kBox});
  if (d.k_star)
    legend.push_back({LegendEntry::Kind::marker, "K* (both scaled)", kInk, hex("#e69f00")});

  const double left = 38, top = 16, bar_w = 9, bar_gap = 8, right = 34;
  const double aw = width - left - bar_gap - bar_w - right;
  const double ah = aw;
  const double below = 30;
  const double height = top + ah + below + legend_height(legend.size(), 2) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_log(d.log_kp, d.log_ks);
  ax.set_limits(d.kp.front(), d.kp.back(), d.ks.front(), d.ks.back());

  {
    ax.clip();
    draw_heat_map(*fig, ax, (lg.array() - c_lo) / (c_hi - c_lo), d.kp.front(), d.kp.back(),
                  d.ks.front(), d.ks.back());

    // Threshold contours on log10 Pc, dilution boundary, ridges, box, markers.
    for (const double level : {d.yellow, d.red}) {
      for (const auto& line : contour_lines(lg, d.kp, d.ks, std::log10(level))) {
        haloed(ax, line, kWhite, 1.1, level == d.yellow);
      }
    }
    if (d.dilution_sum.size() > 0) {
      for (const auto& line : contour_lines(d.dilution_sum, d.kp, d.ks, 0.0)) {
        haloed(ax, line, kInk, 1.0, false, kWhite);
      }
    }
    if (!d.ridge_ks_of_kp.empty()) haloed(ax, d.ridge_ks_of_kp, kInk, 0.8, true, kWhite);
    if (!d.ridge_kp_of_ks.empty()) haloed(ax, d.ridge_kp_of_ks, kInk, 0.8, true, kWhite);
    if (d.box) {
      const auto& b = *d.box;
      ax.polyline({{b[0], b[2]}, {b[1], b[2]}, {b[1], b[3]}, {b[0], b[3]}}, kWhite, 2.4, false,
                  std::nullopt, true);
      ax.polyline({{b[0], b[2]}, {b[1], b[2]}, {b[1], b[3]}, {b[0], b[3]}}, kBox, 1.3, false,
                  std::nullopt, true);
    }
    if (d.k_star) ax.marker({*d.k_star, *d.k_star}, 2.6, hex("#e69f00"), kInk);
    if (d.box_max) ax.marker(*d.box_max, 2.6, kBox, kInk);
    ax.marker({1, 1}, 2.8, kWhite, kInk);
    ax.unclip();
  }
  ax.draw_frame("Kp, primary's sigma scale factor [\xE2\x88\x92]",
                "Ks, secondary's sigma scale factor [\xE2\x88\x92]");
  ax.title("Scaled Pc over Kp and Ks");
  colour_bar(*fig, Rect{left + aw + bar_gap, top, bar_w, ah}, c_lo, c_hi,
             "log\xE2\x82\x81\xE2\x82\x80 Pc [\xE2\x88\x92]", clipped);
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, 2);
  return fig;
}

CurveStyle pc_curve_style(size_t i) {
  // Okabe and Ito's colour-blind-safe hues (blue, reddish purple, bluish green, sky blue), none
  // near the thresholds' red and orange; solid, dashed, dotted and dash-dot tell them apart in
  // grey, where the hues' lightness is close.
  static const CurveStyle kStyles[] = {{"#0072b2", {}},
                                       {"#cc79a7", {5.0, 2.6}},
                                       {"#009e73", {0.8, 2.6}},
                                       {"#56b4e9", {6.0, 2.2, 0.8, 2.2}}};
  return kStyles[i % 4];
}

std::unique_ptr<Figure> pc_scale_curves_plot(const PcCurvesData& d, double width, double scale) {
  double k0 = std::numeric_limits<double>::infinity(), k1 = 0, p_hi = 0;
  for (const auto& c : d.curves) {
    for (size_t i = 0; i < c.k.size(); ++i) {
      k0 = std::min(k0, c.k[i]);
      k1 = std::max(k1, c.k[i]);
      if (c.pc[i] > 0) p_hi = std::max(p_hi, c.pc[i]);
    }
  }
  if (!(k1 > k0)) {
    k0 = 0.1;
    k1 = 10;
  }
  if (!(p_hi > 0)) p_hi = 1e-10;
  // Decades: from the one above the highest curve four down, where the curves' shapes are; a
  // threshold within a decade of that range joins it (a fixed range left tiny-Pc plots empty).
  double e1 = std::ceil(std::log10(p_hi) + 0.05), e0 = e1 - 4;
  for (const double t : {d.red, d.yellow}) {
    if (!(t > 0)) continue;
    const double lt = std::log10(t);
    if (lt > e1 - 1e-9 && lt <= e1 + 1) e1 = std::ceil(lt + 0.05);
    if (lt < e0 + 1e-9 && lt >= e0 - 1) e0 = std::floor(lt - 0.05);
  }
  const double y0 = std::pow(10.0, e0), y1 = std::pow(10.0, e1);
  auto where = [&](double t) -> std::string {
    return t > y1 ? " (above the plot)" : t < y0 ? " (below the plot)" : "";
  };
  const Color yellow = hex("#e69f00");
  std::vector<CurveStyle> styles;
  for (size_t i = 0; i < d.curves.size(); ++i) {
    const auto& c = d.curves[i];
    styles.push_back(d.own_styles ? pc_curve_style(i)
                                  : CurveStyle{c.color, c.dashed ? std::vector<double>{4.0, 2.5}
                                                                 : std::vector<double>{}});
  }
  std::vector<LegendEntry> legend;
  for (size_t i = 0; i < d.curves.size(); ++i) {
    LegendEntry e{LegendEntry::Kind::line, d.curves[i].label, hex(styles[i].color)};
    e.dash = styles[i].dash;
    legend.push_back(e);
  }
  legend.push_back({LegendEntry::Kind::marker, "maximum, K*", kInk, kWhite});
  legend.push_back(
      {LegendEntry::Kind::line, "red " + format_number(d.red, 2) + where(d.red), kBox});
  legend.push_back({LegendEntry::Kind::line,
                    "yellow " + format_number(d.yellow, 2) + where(d.yellow),
                    yellow,
                    {},
                    true});
  const double left = 46, top = 16, right = 10, below = 30;
  const double aw = width - left - right, ah = 0.62 * aw;
  const int columns = legend_columns(legend, width - 12, 2);
  const double height = top + ah + below + legend_height(legend.size(), columns) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_log(true, true);
  ax.set_limits(k0, k1, y0, y1);
  ax.draw_frame("K, sigma scale factor [\xE2\x88\x92]", "Pc [\xE2\x88\x92]");
  ax.title("Pc against covariance scaling");
  ax.clip();
  if (d.red >= y0 && d.red <= y1) ax.polyline({{k0, d.red}, {k1, d.red}}, kBox, 0.9, false);
  if (d.yellow >= y0 && d.yellow <= y1) {
    ax.polyline({{k0, d.yellow}, {k1, d.yellow}}, yellow, 0.9, true);
  }
  ax.polyline({{1, y0}, {1, y1}}, Color{0.5, 0.5, 0.55, 1}, 0.6, true);
  for (size_t ci = 0; ci < d.curves.size(); ++ci) {
    const auto& c = d.curves[ci];
    std::vector<Eigen::Vector2d> pts;
    for (size_t i = 0; i < c.k.size(); ++i) {
      // Below the axis floor the curve is held at it (log axes have no zero).
      pts.push_back({c.k[i], std::max(c.pc[i], y0 * 0.5)});
    }
    ax.dashed_line(pts, hex(styles[ci].color), 1.4, styles[ci].dash);
  }
  for (size_t ci = 0; ci < d.curves.size(); ++ci) {
    const auto& c = d.curves[ci];
    if (c.k_star && c.pc_max && *c.k_star >= k0 && *c.k_star <= k1) {
      ax.marker({*c.k_star, *c.pc_max}, 2.4, kWhite, hex(styles[ci].color));
    }
  }
  ax.unclip();
  // A K* beyond the plotted K range: a note at the edge it lies beyond, in the curve's colour,
  // at the height of the curve's end there (stacked when several share an edge).
  {
    const Rect& r = ax.area();
    double next_y[2] = {-1e9, -1e9};
    for (size_t ci = 0; ci < d.curves.size(); ++ci) {
      const auto& c = d.curves[ci];
      if (!c.k_star || (*c.k_star >= k0 && *c.k_star <= k1) || c.k.empty()) continue;
      const bool low = *c.k_star < k0;
      const double p_edge = low ? c.pc.front() : c.pc.back();
      const double py = ax.py(std::clamp(p_edge > 0 ? p_edge : y0, y0, y1));
      TextStyle ts = tick_style();
      ts.color = hex(styles[ci].color);
      ts.bold = true;
      ts.valign = VAlign::middle;
      ts.align = low ? Align::left : Align::right;
      char k[32];
      std::snprintf(k, sizeof k, "%.2g", *c.k_star);
      const std::string note =
          low ? "\xE2\x86\x90 K* = " + std::string(k) : "K* = " + std::string(k) + " \xE2\x86\x92";
      // Beside the curve's end (below it when there is room), inside the frame.
      double y = std::clamp(py + 8, r.y + 6, r.y + r.h - 6);
      double& stack = next_y[low ? 0 : 1];
      if (y < stack) y = stack;
      stack = y + 10;
      fig->text(low ? r.x + 3 : r.x + r.w - 3, y, note, ts);
    }
  }
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, columns);
  return fig;
}

std::unique_ptr<Figure> ks_plot(const KsPlotData& d, double width, double scale) {
  const boost::math::chi_squared_distribution<double> chi2(d.nu);
  std::vector<double> s = d.m2;
  std::sort(s.begin(), s.end());
  double x1 = boost::math::quantile(chi2, 0.995);
  for (const auto& [name, k] : d.ks) {
    if (!s.empty()) x1 = std::max(x1, std::min(s.back() / (k * k), 4 * x1));
  }
  const char* colors[] = {"#440154", "#21918c", "#3b528b", "#5ec962", "#fde725"};
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "\xCF\x87\xC2\xB2(" + std::to_string(d.nu) + ") CDF", kInk},
      {LegendEntry::Kind::patch,
       "band \xC2\xB1" + format_number(d.d_crit, 3) + ", \xCE\xB1 " + format_number(d.alpha, 2),
       Color{0.6, 0.6, 0.65, 1}, Color{0.6, 0.6, 0.65, 0.25}}};
  for (size_t i = 0; i < d.ks.size(); ++i) {
    legend.push_back({LegendEntry::Kind::line, d.ks[i].first, hex(colors[i % 5]), {}, i == 0});
  }
  const double left = 40, top = 16, right = 10, below = 30;
  const double aw = width - left - right, ah = 0.62 * aw;
  const double height = top + ah + below + legend_height(legend.size(), 2) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_limits(0, x1, 0, 1.0);
  ax.draw_frame("M\xC2\xB2 / k\xC2\xB2 [\xE2\x88\x92]", "cumulative fraction [\xE2\x88\x92]");
  ax.title("Covariance realism: KS test (n = " + std::to_string(s.size()) + ")");
  ax.clip();
  std::vector<Eigen::Vector2d> cdf, upper, lower;
  for (int i = 0; i <= 200; ++i) {
    const double x = x1 * i / 200.0, f = boost::math::cdf(chi2, x);
    cdf.push_back({x, f});
    upper.push_back({x, std::min(1.0, f + d.d_crit)});
    lower.push_back({x, std::max(0.0, f - d.d_crit)});
  }
  std::vector<Eigen::Vector2d> band = upper;
  band.insert(band.end(), lower.rbegin(), lower.rend());
  ax.polyline(band, Color{0, 0, 0, 0}, 0.1, false, Color{0.6, 0.6, 0.65, 0.25}, true);
  ax.polyline(cdf, kInk, 1.2, false);
  const double n = static_cast<double>(s.size());
  for (size_t c = 0; c < d.ks.size(); ++c) {
    const double k2 = d.ks[c].second * d.ks[c].second;
    std::vector<Eigen::Vector2d> steps = {{0, 0}};
    for (size_t i = 0; i < s.size(); ++i) {
      steps.push_back({s[i] / k2, i / n});
      steps.push_back({s[i] / k2, (i + 1) / n});
    }
    steps.push_back({x1 * 2, 1.0});
    ax.polyline(steps, hex(colors[c % 5]), 1.0, c == 0);
  }
  ax.unclip();
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, 2);
  return fig;
}

// The ranges of a Pc history plot: days to TCA from 0 to the earliest CDM (whole days, at least
// 1), and Pc decades covering the positive values and both thresholds (at most 12 decades).
namespace {
struct HistoryRanges {
  double t1, y0, y1;
};
HistoryRanges history_ranges(const HistoryPlotData& d) {
  double t1 = 1;
  for (double t : d.days_to_tca) t1 = std::max(t1, t);
  double p_hi = d.red, p_lo = d.yellow;
  for (const auto* v : {&d.pc, &d.pc_box_max}) {
    for (double p : *v) {
      if (p > 0) {
        p_hi = std::max(p_hi, p);
        p_lo = std::min(p_lo, p);
      }
    }
  }
  const double y1 = std::pow(10.0, std::ceil(std::log10(p_hi) + 0.05));
  const double y0 = std::max(std::pow(10.0, std::floor(std::log10(p_lo) - 0.05)), y1 * 1e-12);
  return {std::ceil(t1), y0, y1};
}
}  // namespace

std::unique_ptr<Figure> history_plot(const HistoryPlotData& d, double width, double scale) {
  double t0 = 0;
  const HistoryRanges r = history_ranges(d);
  const double t1 = r.t1, y0 = r.y0, y1 = r.y1;
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "nominal Pc", hex("#3b528b")},
      {LegendEntry::Kind::line, "red " + format_number(d.red, 2), kBox},
      {LegendEntry::Kind::line, "yellow " + format_number(d.yellow, 2), hex("#e69f00"), {}, true}};
  if (!d.pc_box_max.empty()) {
    legend.insert(legend.begin() + 1,
                  {LegendEntry::Kind::line, "box maximum Pc", hex("#21918c"), {}, true});
  }
  legend.push_back({LegendEntry::Kind::line, "miss distance", hex("#440154")});
  legend.push_back(
      {LegendEntry::Kind::line, "covariance size (major \xCF\x83)", hex("#5ec962"), {}, true});
  const double left = 46, top = 16, right = 10, gap = 30, below = 30;
  const double aw = width - left - right, ah = 0.42 * aw, ah2 = 0.30 * aw;
  const double height = top + ah + gap + ah2 + below + legend_height(legend.size(), 2) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  // Time runs left to right towards TCA: days before TCA, decreasing to the right, so the
  // labels read as positive days rather than negative times.
  auto xs = [&](const std::vector<double>& y, double floor) {
    std::vector<Eigen::Vector2d> pts;
    for (size_t i = 0; i < y.size() && i < d.days_to_tca.size(); ++i) {
      pts.push_back({d.days_to_tca[i], std::max(y[i], floor)});
    }
    return pts;
  };
  {
    Axes ax(*fig, Rect{left, top, aw, ah});
    ax.set_log(false, true);
    ax.set_reversed_x(true);
    ax.set_limits(t0, t1, y0, y1);
    ax.draw_frame("", "Pc [\xE2\x88\x92]");
    ax.title("Event history");
    ax.clip();
    ax.polyline({{t0, d.red}, {t1, d.red}}, kBox, 0.9, false);
    ax.polyline({{t0, d.yellow}, {t1, d.yellow}}, hex("#e69f00"), 0.9, true);
    ax.polyline(xs(d.pc, y0 * 0.5), hex("#3b528b"), 1.3, false);
    for (const auto& p : xs(d.pc, y0 * 0.5)) ax.marker(p, 1.6, hex("#3b528b"), hex("#3b528b"));
    if (!d.pc_box_max.empty()) ax.polyline(xs(d.pc_box_max, y0 * 0.5), hex("#21918c"), 1.1, true);
    ax.unclip();
  }
  {
    double m_hi = 1;
    for (const auto* v : {&d.miss_m, &d.sigma_m}) {
      for (double m : *v) m_hi = std::max(m_hi, m);
    }
    double m_lo = m_hi;
    for (const auto* v : {&d.miss_m, &d.sigma_m}) {
      for (double m : *v) {
        if (m > 0) m_lo = std::min(m_lo, m);
      }
    }
    Axes ax(*fig, Rect{left, top + ah + gap, aw, ah2});
    ax.set_log(false, true);
    ax.set_reversed_x(true);
    ax.set_limits(t0, t1, std::pow(10.0, std::floor(std::log10(m_lo))),
                  std::pow(10.0, std::ceil(std::log10(m_hi) + 1e-9)));
    ax.draw_frame("days before TCA [d]", "distance [m]");
    ax.clip();
    ax.polyline(xs(d.miss_m, 1e-3), hex("#440154"), 1.2, false);
    ax.polyline(xs(d.sigma_m, 1e-3), hex("#5ec962"), 1.2, true);
    ax.unclip();
  }
  draw_legend(*fig, legend, 8, top + ah + gap + ah2 + below, width - 12, 2);
  return fig;
}

std::unique_ptr<Figure> pc_trend_sparkline(const HistoryPlotData& d, const std::string& title,
                                           double width, double scale) {
  const HistoryRanges r = history_ranges(d);
  const double t1 = r.t1, y0 = r.y0, y1 = r.y1;
  // Short: the trend and where it stands against the thresholds, not the values (the history
  // page has the full plot). The x axis is named in the title to save a line.
  const double left = 46, top = 12, right = 34, below = 13, ah = 20;
  auto fig = std::make_unique<Figure>(width, top + ah + below, scale);
  Axes ax(*fig, Rect{left, top, width - left - right, ah});
  ax.set_log(false, true);
  ax.set_reversed_x(true);
  ax.set_limits(0, t1, y0, y1);
  ax.set_y_ticks({d.yellow, d.red}, {format_number(d.yellow, 2), format_number(d.red, 2)});
  ax.draw_frame("", "");
  TextStyle ts;
  ts.size_pt = 8.2;
  ts.bold = true;
  fig->text(left, top - 3, title, ts);
  ax.clip();
  ax.polyline({{0, d.red}, {t1, d.red}}, kBox, 0.9, false);
  ax.polyline({{0, d.yellow}, {t1, d.yellow}}, hex("#e69f00"), 0.9, true);
  std::vector<Eigen::Vector2d> pts, box;
  for (size_t i = 0; i < d.pc.size() && i < d.days_to_tca.size(); ++i) {
    pts.push_back({d.days_to_tca[i], std::max(d.pc[i], y0 * 0.5)});
    if (i < d.pc_box_max.size()) {
      box.push_back({d.days_to_tca[i], std::max(d.pc_box_max[i], y0 * 0.5)});
    }
  }
  if (!box.empty()) ax.polyline(box, hex("#21918c"), 1.0, true);
  ax.polyline(pts, hex("#3b528b"), 1.3, false);
  for (const auto& p : pts) ax.marker(p, 1.5, hex("#3b528b"), hex("#3b528b"));
  if (!pts.empty()) ax.marker(pts.back(), 2.6, hex("#3b528b"), hex("#ffffff"));
  ax.unclip();
  // The threshold names at the right end of their lines, outside the axes; the series' names
  // at the right of the title line.
  TextStyle ls;
  ls.size_pt = 7.4;
  ls.valign = VAlign::middle;
  ls.color = kBox;
  fig->text(width - right + 4, ax.py(d.red), "red", ls);
  ls.color = hex("#b07800");
  fig->text(width - right + 4, ax.py(d.yellow), "yellow", ls);
  ls.valign = VAlign::baseline;
  ls.align = Align::right;
  ls.color = hex("#3b528b");
  fig->text(width - right, top - 3,
            box.empty() ? "\xE2\x80\x94 nominal Pc" : "\xE2\x80\x94 nominal Pc   - - box maximum",
            ls);
  return fig;
}

}  // namespace apsis::report
