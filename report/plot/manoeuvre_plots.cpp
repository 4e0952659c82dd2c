#include "report/plot/manoeuvre_plots.h"

#include <algorithm>
#include <cmath>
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
const Color kMissLine{0.93, 0.93, 0.96, 0.95};
const Color kRed = hex("#d62728");
const Color kYellow = hex("#e69f00");
const Color kMark = hex("#e69f00");
const char* kMinus = "\xE2\x88\x92";

void haloed(Axes& ax, const std::vector<Eigen::Vector2d>& pts, const Color& c, double w,
            const std::vector<double>& dash, Color halo = kHalo) {
  ax.dashed_line(pts, halo, w + 1.2, dash);
  ax.dashed_line(pts, c, w, dash);
}

// The rows of the grid stand for their dv values: the y coordinate of a value is its row index,
// interpolated in log |dv| between rows of one sign (linearly across zero). NaN outside.
double dv_coordinate(const std::vector<double>& dv, double v) {
  for (size_t i = 0; i + 1 < dv.size(); ++i) {
    const double a = dv[i], b = dv[i + 1];
    if (v < a || v > b) continue;
    if (a * b > 0) {
      const double f = (std::log(std::abs(v)) - std::log(std::abs(a))) /
                       (std::log(std::abs(b)) - std::log(std::abs(a)));
      return i + f;
    }
    return i + (v - a) / (b - a);
  }
  if (!dv.empty() && v == dv.back()) return dv.size() - 1.0;
  return std::numeric_limits<double>::quiet_NaN();
}

// The dv of a row coordinate (nearest row) [m/s].
double dv_value_at(const std::vector<double>& dv, double coordinate) {
  const long i = std::clamp<long>(std::lround(coordinate), 0, static_cast<long>(dv.size()) - 1);
  return dv[i];
}

std::string mm_per_s(double v_mps) {
  const double mm = v_mps * 1e3;
  const std::string s = log_tick_labels({std::abs(mm)}).front();
  return (mm < 0 ? std::string(kMinus) : std::string()) + s;
}

// Decade ticks of dv in mm/s within each sign's range of the grid, every other decade when
// there are too many.
void dv_ticks(const std::vector<double>& dv, std::vector<double>& at,
              std::vector<std::string>& labels) {
  std::vector<std::pair<double, double>> found;
  for (int sign : {-1, 1}) {
    double lo = 1e300, hi = 0;
    for (double v : dv) {
      if (v * sign > 0) lo = std::min(lo, std::abs(v)), hi = std::max(hi, std::abs(v));
    }
    for (int k = -6; k <= 2; ++k) {
      const double m = std::pow(10.0, k);
      if (m < lo * (1 - 1e-9) || m > hi * (1 + 1e-9)) continue;
      const double c = dv_coordinate(dv, sign * m);
      if (std::isfinite(c)) found.push_back({c, sign * m});
    }
  }
  std::sort(found.begin(), found.end());
  const size_t step = found.size() > 11 ? 2 : 1;
  for (size_t i = 0; i < found.size(); i += step) {
    at.push_back(found[i].first);
    labels.push_back(mm_per_s(found[i].second));
  }
}

// Miss-distance contour levels within the grid's range: 1-2-5 steps, at most four.
std::vector<double> miss_levels(const Eigen::MatrixXd& miss) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (long i = 0; i < miss.size(); ++i) {
    const double m = miss.data()[i];
    if (!std::isfinite(m)) continue;
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  std::vector<double> levels;
  for (int k = 0; k <= 7; ++k) {
    for (double f : {1.0, 2.0, 5.0}) {
      const double l = f * std::pow(10.0, k);
      if (l > lo && l < hi) levels.push_back(l);
    }
  }
  while (levels.size() > 4) {
    std::vector<double> thinned;
    for (size_t i = 0; i < levels.size(); i += 2) thinned.push_back(levels[i]);
    levels = thinned;
  }
  return levels;
}

std::string metres(double m) {
  return m >= 1000 ? log_tick_labels({m / 1000}).front() + " km"
                   : log_tick_labels({m}).front() + " m";
}

}  // namespace

std::unique_ptr<Figure> manoeuvre_trade_plot(const ManoeuvrePlotData& d, double width,
                                             double scale) {
  const long ny = d.pc.rows(), nx = d.pc.cols();
  // log10 of both maps on one colour scale: from the top decade down at most ten.
  auto log_of = [](const Eigen::MatrixXd& p) {
    Eigen::MatrixXd lg(p.rows(), p.cols());
    for (long i = 0; i < p.size(); ++i) {
      const double v = p.data()[i];
      lg.data()[i] = v > 0 ? std::log10(v) : std::isnan(v) ? std::nan("") : -400;
    }
    return lg;
  };
  const Eigen::MatrixXd lg_pc = log_of(d.pc), lg_box = log_of(d.pc_box);
  double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
  for (const Eigen::MatrixXd* m : {&lg_pc, &lg_box}) {
    for (long i = 0; i < m->size(); ++i) {
      const double v = m->data()[i];
      if (!std::isfinite(v)) continue;
      hi = std::max(hi, v);
      lo = std::min(lo, v);
    }
  }
  if (!std::isfinite(hi)) hi = 0, lo = -1;
  const double c_hi = std::ceil(hi + 1e-9);
  double c_lo = std::floor(lo);
  const bool clipped = c_lo < c_hi - 10;
  if (clipped) c_lo = c_hi - 10;
  if (c_lo >= c_hi) c_lo = c_hi - 1;

  std::vector<double> rows(ny);
  for (long i = 0; i < ny; ++i) rows[i] = double(i);
  std::vector<double> tick_at;
  std::vector<std::string> tick_labels;
  dv_ticks(d.dv_mps, tick_at, tick_labels);
  const std::vector<double> levels = miss_levels(d.miss_m);

  const std::string dv_axis = d.direction == "best" ? "|\xCE\x94v|, best direction [mm/s]"
                                                    : "\xCE\x94v along " + d.direction + " [mm/s]";
  const std::vector<double> kPostDash{1.2, 1.6};
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line,
       "Pc = " + format_number(d.post, 2) + " (post-manoeuvre target)",
       kWhite,
       {},
       false,
       {},
       kHalo},
      {LegendEntry::Kind::line,
       "Pc = " + format_number(d.red, 2) + " (red)",
       kWhite,
       {},
       false,
       {4.0, 2.0},
       kHalo},
      {LegendEntry::Kind::line,
       "miss distance [m, km as labelled]",
       kMissLine,
       {},
       false,
       kPostDash,
       kHalo},
  };
  if (d.recommended_lead && d.recommended_dv) {
    legend.push_back({LegendEntry::Kind::marker, "recommended burn", kInk, kMark});
  }
  if (d.deadline_lead_h) {
    legend.push_back({LegendEntry::Kind::line, "decision deadline", kInk, {}, false, {6.0, 2.0}});
  }
  // The lower plot's lines.
  legend.push_back({LegendEntry::Kind::line, "Pc\xE2\x80\xB2 (1, 1) against lead", hex("#0072b2")});
  legend.push_back({LegendEntry::Kind::line,
                    "Pc\xE2\x80\xB2 box maximum against lead",
                    hex("#cc79a7"),
                    {},
                    false,
                    {5.0, 2.6}});
  legend.push_back({LegendEntry::Kind::line, "red " + format_number(d.red, 2), kRed});
  legend.push_back({LegendEntry::Kind::line, "post " + format_number(d.post, 2), kInk, {}, true});
  legend.push_back({LegendEntry::Kind::line,
                    "yellow " + format_number(d.yellow, 2),
                    kYellow,
                    {},
                    false,
                    {4.0, 2.5}});

  const double left = 44, top = 28, gap = 12, bar_gap = 8, bar_w = 9, right = 34;
  const double aw = (width - left - gap - bar_gap - bar_w - right) / 2;
  const double ah = 0.8 * aw;
  const double curve_top = top + ah + 52, curve_h = 0.26 * width * 0.5;
  const double below = 30;
  const int columns = legend_columns(legend, width - 12, 3);
  const double height = curve_top + curve_h + below + legend_height(legend.size(), columns) + 6;
  auto fig = std::make_unique<Figure>(width, height, scale);
  {
    // Keep tick labels at least 9 pt apart, dropping the one nearer zero of a crowded pair (the
    // two smallest magnitudes meet where the signs change).
    const double row_pt = ah / std::max<long>(1, ny);
    std::vector<double> at;
    std::vector<std::string> lab;
    for (size_t i = 0; i < tick_at.size(); ++i) {
      if (!at.empty() && (tick_at[i] - at.back()) * row_pt < 9) {
        const double prev = std::abs(dv_value_at(d.dv_mps, at.back()));
        const double here = std::abs(dv_value_at(d.dv_mps, tick_at[i]));
        if (here <= prev) continue;
        at.pop_back();
        lab.pop_back();
      }
      at.push_back(tick_at[i]);
      lab.push_back(tick_labels[i]);
    }
    tick_at = at;
    tick_labels = lab;
  }

  {
    // The grid's context in one line above the maps (the page's heading names the figure).
    TextStyle sub = tick_style();
    sub.valign = VAlign::top;
    std::string note = "Lead time before TCA";
    if (d.period_h > 0) note += " (one orbit = " + format_number(d.period_h, 3) + " h)";
    note += "; " + d.box_label + ".";
    fig->text(8, 4, note, sub);
  }

  const double x0 = d.lead_h.front(), x1 = d.lead_h.back();
  for (int panel = 0; panel < 2; ++panel) {
    const Eigen::MatrixXd& lg = panel == 0 ? lg_pc : lg_box;
    Axes ax(*fig, Rect{left + panel * (aw + gap), top, aw, ah});
    ax.set_reversed_x(true);  // time runs left to right: the earliest burn on the left
    const double xpad = nx > 1 ? 0.5 * (x1 - x0) / (nx - 1) : 0.5;
    ax.set_limits(x0 - xpad, x1 + xpad, -0.5, ny - 0.5);
    if (panel == 0) {
      ax.set_y_ticks(tick_at, tick_labels);
    } else {
      ax.set_y_ticks(tick_at, std::vector<std::string>(tick_at.size()));
    }
    ax.clip();
    // One cell a node, edges halfway between nodes (the lead grid may be uneven).
    cairo_t* cr = fig->cr();
    for (long j = 0; j < nx; ++j) {
      const double xa = j == 0 ? x0 - xpad : 0.5 * (d.lead_h[j - 1] + d.lead_h[j]);
      const double xb = j == nx - 1 ? x1 + xpad : 0.5 * (d.lead_h[j] + d.lead_h[j + 1]);
      for (long i = 0; i < ny; ++i) {
        const double v = lg(i, j);
        fig->set_color(std::isnan(v) ? Color{0.8, 0.8, 0.8, 1}
                                     : viridis((v - c_lo) / (c_hi - c_lo)));
        const double pxa = ax.px(xa), pxb = ax.px(xb);
        const double pya = ax.py(i - 0.5), pyb = ax.py(i + 0.5);
        cairo_rectangle(cr, std::min(pxa, pxb) - 0.15, std::min(pya, pyb) - 0.15,
                        std::abs(pxb - pxa) + 0.3, std::abs(pyb - pya) + 0.3);
        cairo_fill(cr);
      }
    }
    for (size_t li = 0; li < levels.size(); ++li) {
      const double level = levels[li];
      const auto lines = contour_lines(d.miss_m, d.lead_h, rows, level);
      size_t longest = 0;
      for (size_t k = 0; k < lines.size(); ++k) {
        if (lines[k].size() > lines[longest].size()) longest = k;
      }
      for (const auto& line : lines) haloed(ax, line, kMissLine, 0.6, kPostDash);
      if (!lines.empty() && lines[longest].size() > 2) {
        // The label where the line crosses a lead staggered by level (30 %, 50 %, 70 %, ... of
        // the axis from the left), so that labels of neighbouring levels do not meet.
        const double want = ax.area().x + ax.area().w * (0.3 + 0.2 * (li % 3));
        Eigen::Vector2d p = lines[longest].front();
        for (const auto& q : lines[longest]) {
          if (std::abs(ax.px(q(0)) - want) < std::abs(ax.px(p(0)) - want)) p = q;
        }
        TextStyle ts = tick_style();
        ts.size_pt *= 0.9;
        ts.color = kWhite;
        ts.align = Align::center;
        ts.valign = VAlign::middle;
        double w = 0, h = 0;
        const std::string label = metres(level);
        fig->measure(label, ts, w, h);
        // Kept whole inside the frame (a line that ends at the edge is labelled beside it).
        const Rect& ar = ax.area();
        const double lx = std::clamp(ax.px(p(0)), ar.x + w / 2 + 2, ar.x + ar.w - w / 2 - 2);
        const double ly = std::clamp(ax.py(p(1)), ar.y + h / 2 + 1, ar.y + ar.h - h / 2 - 1);
        fig->set_color(kHalo);
        cairo_rectangle(cr, lx - w / 2 - 1, ly - h / 2, w + 2, h);
        cairo_fill(cr);
        fig->text(lx, ly, label, ts);
      }
    }
    for (const auto& line : contour_lines(lg, d.lead_h, rows, std::log10(d.red))) {
      haloed(ax, line, kWhite, 1.0, {4.0, 2.0});
    }
    for (const auto& line : contour_lines(lg, d.lead_h, rows, std::log10(d.post))) {
      haloed(ax, line, kWhite, 1.3, {});
    }
    if (d.deadline_lead_h) {
      haloed(ax, {{*d.deadline_lead_h, -0.5}, {*d.deadline_lead_h, ny - 0.5}}, kInk, 0.9,
             {6.0, 2.0}, kWhite);
    }
    if (d.recommended_lead && d.recommended_dv) {
      ax.marker({d.lead_h[*d.recommended_lead], double(*d.recommended_dv)}, 3.0, kMark, kInk);
    }
    ax.unclip();
    ax.draw_frame("lead time before TCA [h]", panel == 0 ? dv_axis : "");
    ax.title(panel == 0 ? "Post-burn Pc\xE2\x80\xB2 (nominal covariances)"
                        : "Pc\xE2\x80\xB2 maximum over the realistic box");
  }
  colour_bar(*fig, Rect{left + 2 * aw + gap + bar_gap, top, bar_w, ah}, c_lo, c_hi,
             "log\xE2\x82\x81\xE2\x82\x80 Pc\xE2\x80\xB2 [\xE2\x88\x92]", clipped);

  // Pc' and Pc'_box against lead time for the recommended dv; with none, the largest |dv| when
  // no burn reaches the target, the smallest when none is needed.
  {
    size_t col = 0;
    if (d.recommended_dv) {
      col = *d.recommended_dv;
    } else {
      for (size_t i = 0; i < d.dv_mps.size(); ++i) {
        const double a = std::abs(d.dv_mps[i]), b = std::abs(d.dv_mps[col]);
        if (d.burn_needed ? a > b : a < b) col = i;
      }
    }
    std::vector<Eigen::Vector2d> c_pc, c_box;
    double p_hi = 0, p_lo = 1;
    for (long j = 0; j < nx; ++j) {
      for (double v : {d.pc(col, j), d.pc_box(col, j)}) {
        if (v > 0) p_hi = std::max(p_hi, v), p_lo = std::min(p_lo, v);
      }
    }
    for (const double t : {d.post, d.red}) p_hi = std::max(p_hi, t), p_lo = std::min(p_lo, t);
    double e1 = std::ceil(std::log10(p_hi) + 0.05), e0 = std::floor(std::log10(p_lo) - 0.05);
    e0 = std::max(e0, e1 - 12);
    const double y0 = std::pow(10.0, e0), y1 = std::pow(10.0, e1);
    for (long j = 0; j < nx; ++j) {
      c_pc.push_back({d.lead_h[j], std::clamp(d.pc(col, j), y0 * 0.5, y1)});
      c_box.push_back({d.lead_h[j], std::clamp(d.pc_box(col, j), y0 * 0.5, y1)});
    }
    const double cw = width - left - right - 6;
    Axes ax(*fig, Rect{left, curve_top, cw, curve_h});
    ax.set_reversed_x(true);
    ax.set_log(false, true);
    ax.set_limits(x0, x1, y0, y1);
    ax.draw_frame("lead time before TCA [h]", "Pc\xE2\x80\xB2 [\xE2\x88\x92]");
    // The burn's dv with the table's 3 significant digits (a tick label's "5" would not match
    // the table's 5.48).
    const double dv_mm = d.dv_mps[col] * 1e3;
    ax.title("Pc\xE2\x80\xB2 against lead time at \xCE\x94v = " +
             (dv_mm < 0 ? std::string(kMinus) : std::string()) + format_number(std::abs(dv_mm), 3) +
             " mm/s" +
             (d.recommended_dv ? " (the recommended burn)"
              : d.burn_needed  ? " (no feasible burn)"
                               : " (the grid's smallest burn: none is needed)"));
    ax.clip();
    ax.polyline({{x0, d.red}, {x1, d.red}}, kRed, 0.9, false);
    ax.polyline({{x0, d.post}, {x1, d.post}}, kInk, 0.9, true);
    if (d.yellow >= y0 && d.yellow <= y1) {
      ax.dashed_line({{x0, d.yellow}, {x1, d.yellow}}, kYellow, 0.9, {4.0, 2.5});
    }
    ax.dashed_line(c_pc, hex("#0072b2"), 1.4, {});
    ax.dashed_line(c_box, hex("#cc79a7"), 1.4, {5.0, 2.6});
    if (d.deadline_lead_h) {
      ax.dashed_line({{*d.deadline_lead_h, y0}, {*d.deadline_lead_h, y1}}, kInk, 0.9, {6.0, 2.0});
    }
    if (d.recommended_lead && d.recommended_dv) {
      const size_t j = *d.recommended_lead;
      ax.marker({d.lead_h[j], std::clamp(d.pc_box(col, j), y0, y1)}, 3.0, kMark, kInk);
    }
    ax.unclip();
  }
  draw_legend(*fig, legend, 8, curve_top + curve_h + below, width - 12, columns);
  return fig;
}

}  // namespace apsis::report
