#include "report/plot/uq_plots.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "report/plot/axes.h"
#include "report/plot/colormap.h"
#include "report/plot/ticks.h"

namespace apsis::report {

namespace {

const Color kInk{0.13, 0.13, 0.16, 1};
const Color kBand{0.13, 0.57, 0.55, 0.28};      // viridis #21918c, translucent
const Color kLine = hex("#3b528b");             // viridis blue
const Color kRequirement{0.84, 0.15, 0.16, 1};  // #d62728, the same red as the realistic box
const Color kRequirementFill{0.84, 0.15, 0.16, 0.07};
const Color kMarker{0.40, 0.40, 0.45, 1};

// Range [lo, hi] of a sample widened by 4 % a side (and to a unit when it is a single value).
std::pair<double, double> padded_range(std::vector<double> v,
                                       std::optional<std::pair<double, double>> also = {}) {
  double lo = v.empty() ? 0 : *std::min_element(v.begin(), v.end());
  double hi = v.empty() ? 1 : *std::max_element(v.begin(), v.end());
  if (also) {
    if (std::isfinite(also->first)) lo = std::min(lo, also->first);
    if (std::isfinite(also->second)) hi = std::max(hi, also->second);
  }
  if (!(hi > lo)) {
    const double w = std::max(1e-9, std::abs(lo) * 0.01 + (lo == 0 ? 1 : 0));
    lo -= w;
    hi += w;
  }
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::vector<Eigen::Vector2d> ecdf_steps(std::vector<double> v, double x0, double x1) {
  std::sort(v.begin(), v.end());
  std::vector<Eigen::Vector2d> pts = {{x0, 0}};
  const double n = static_cast<double>(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    pts.push_back({v[i], i / n});
    pts.push_back({v[i], (i + 1) / n});
  }
  pts.push_back({x1, 1});
  return pts;
}

// The axis range: the given one padded by 4 % a side, or the whole sample's.
std::pair<double, double> axis_range(const std::vector<double>& v,
                                     const std::optional<std::pair<double, double>>& given) {
  if (!given) return padded_range(v);
  return padded_range({given->first, given->second});
}

// "<- 19 runs below, down to -812 km" when values fall outside the drawn x range [x0, x1], else
// empty. Drawn on its own row between the title and the frame (title_and_off_scale_note): inside
// the axes it ran over the percentile markers' vertical labels and the curve.
std::string off_scale_text(const std::vector<double>& v, double x0, double x1,
                           const std::string& unit) {
  int below = 0, above = 0;
  double lowest = x0, highest = x1;
  for (double x : v) {
    if (x < x0) {
      ++below;
      lowest = std::min(lowest, x);
    } else if (x > x1) {
      ++above;
      highest = std::max(highest, x);
    }
  }
  if (below + above == 0) return "";
  std::string t;
  const std::string u = unit.empty() ? "" : " " + unit;
  if (below)
    t += "\xE2\x86\x90 " + std::to_string(below) + (below == 1 ? " run" : " runs") +
         " below, down to " + format_number(lowest, 3) + u;
  if (above)
    t += std::string(below ? "; " : "") + std::to_string(above) + (above == 1 ? " run" : " runs") +
         " above, up to " + format_number(highest, 3) + u + " \xE2\x86\x92";
  return t;
}

constexpr double kOffScaleRow = 9;  // [pt] the note's row above the frame

// The title, raised by the note's row when there is a note, and the note under it.
void title_and_off_scale_note(Figure& fig, const Axes& ax, const std::string& title,
                              const std::string& note) {
  TextStyle s = title_style();
  s.valign = VAlign::bottom;
  const Rect a = ax.area();
  fig.text(a.x, a.y - 4.5 - (note.empty() ? 0 : kOffScaleRow), title, s);
  if (note.empty()) return;
  TextStyle ts = tick_style();
  ts.size_pt = 6.3;
  ts.color = kRequirement;
  ts.valign = VAlign::bottom;
  fig.text(a.x, a.y - 2, note, ts);
}

void requirement_band(Axes& ax, const std::optional<std::pair<double, double>>& req) {
  if (!req) return;
  const double a = std::isfinite(req->first) ? req->first : ax.x0();
  const double b = std::isfinite(req->second) ? req->second : ax.x1();
  // Outside the requirement is shaded; its limits are red lines.
  ax.polyline({{ax.x0(), ax.y0()}, {a, ax.y0()}, {a, ax.y1()}, {ax.x0(), ax.y1()}},
              Color{0, 0, 0, 0}, 0.1, false, kRequirementFill, true);
  ax.polyline({{b, ax.y0()}, {ax.x1(), ax.y0()}, {ax.x1(), ax.y1()}, {b, ax.y1()}},
              Color{0, 0, 0, 0}, 0.1, false, kRequirementFill, true);
  if (std::isfinite(req->first)) ax.polyline({{a, ax.y0()}, {a, ax.y1()}}, kRequirement, 0.9, true);
  if (std::isfinite(req->second))
    ax.polyline({{b, ax.y0()}, {b, ax.y1()}}, kRequirement, 0.9, true);
}

void markers(Figure& fig, Axes& ax, const std::vector<std::pair<double, std::string>>& m) {
  TextStyle ts = tick_style();
  ts.size_pt = 6.5;
  ts.color = kMarker;
  ts.angle_deg = 90;
  ts.valign = VAlign::bottom;
  ts.align = Align::right;
  for (const auto& [x, label] : m) {
    if (x < ax.x0() || x > ax.x1()) continue;
    ax.polyline({{x, ax.y0()}, {x, ax.y1()}}, kMarker, 0.6, true);
    // The label reads upwards on the line's left; a line within a label's height of the
    // frame's left edge gets it on its right instead (on the left it was clipped away, leaving a
    // line without its percentile).
    TextStyle side = ts;
    double dx = -1.5;
    if (ax.px(x) - ax.area().x < ts.size_pt * 1.6) {
      side.valign = VAlign::top;
      dx = 1.5;
    }
    fig.text(ax.px(x) + dx, ax.area().y + 3, label, side);
  }
}

}  // namespace

std::unique_ptr<Figure> cdf_band_plot(const CdfBandPlotData& d, double width, double scale) {
  const double left = 40, top_base = 16, right = 10, below = 30;
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "CDF of " + std::to_string(d.values.size()) + " runs", kLine}};
  if (!d.grid.empty()) legend.push_back({LegendEntry::Kind::patch, d.band_label, kBand, kBand});
  if (d.requirement)
    legend.push_back({LegendEntry::Kind::line, "requirement", kRequirement, {}, true});
  const auto [x0, x1] = axis_range(d.values, d.x_range);
  const std::string note = off_scale_text(d.values, x0, x1, d.unit);
  const double top = top_base + (note.empty() ? 0 : kOffScaleRow);
  const double aw = width - left - right, ah = 0.62 * aw;
  const double height = top + ah + below + legend_height(legend.size(), 2) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_limits(x0, x1, 0, 1);
  ax.draw_frame(d.xlabel, "cumulative probability [\xE2\x88\x92]");
  title_and_off_scale_note(*fig, ax, d.title, note);
  ax.clip();
  requirement_band(ax, d.requirement);
  if (!d.grid.empty()) {
    std::vector<Eigen::Vector2d> band;
    for (size_t i = 0; i < d.grid.size(); ++i) band.push_back({d.grid[i], d.hi[i]});
    for (size_t i = d.grid.size(); i-- > 0;) band.push_back({d.grid[i], d.lo[i]});
    ax.polyline(band, Color{0, 0, 0, 0}, 0.1, false, kBand, true);
  }
  ax.polyline(ecdf_steps(d.values, x0, x1), kLine, 1.0);
  markers(*fig, ax, d.markers);
  ax.unclip();
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, 2);
  return fig;
}

std::unique_ptr<Figure> histogram_plot(const HistogramPlotData& d, double width, double scale) {
  const double left = 44, right = 10, below = 30;
  auto [x0, x1] = axis_range(d.values, d.x_range);
  const std::string note = off_scale_text(d.values, x0, x1, d.unit);
  const double top = 16 + (note.empty() ? 0 : kOffScaleRow);
  const double aw = width - left - right, ah = 0.55 * aw;
  auto fig = std::make_unique<Figure>(width, top + ah + below + 2, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  const int bins = std::max(1, d.bins);
  const double w = (x1 - x0) / bins;
  std::vector<int> count(bins, 0);
  for (double v : d.values) {
    if (v >= x0 && v <= x1) count[std::clamp(static_cast<int>((v - x0) / w), 0, bins - 1)]++;
  }
  const int peak = count.empty() ? 1 : std::max(1, *std::max_element(count.begin(), count.end()));
  ax.set_limits(x0, x1, 0, peak * 1.1);
  ax.draw_frame(d.xlabel, "runs a bin [\xE2\x88\x92]");
  title_and_off_scale_note(*fig, ax, d.title, note);
  ax.clip();
  requirement_band(ax, d.requirement);
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    const double a = x0 + b * w;
    ax.polyline({{a, 0},
                 {a + w, 0},
                 {a + w, static_cast<double>(count[b])},
                 {a, static_cast<double>(count[b])}},
                Color{1, 1, 1, 1}, 0.4, false, hex("#31688e", 0.85), true);
  }
  markers(*fig, ax, d.markers);
  ax.unclip();
  return fig;
}

std::unique_ptr<Figure> filtering_cdf_plot(const FilteringCdfData& d, double width, double scale) {
  const double left = 40, top = 16, right = 10, below = 30;
  const Color b_color = hex("#21918c"), nb_color = hex("#440154");
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::line, "behavioural (n = " + std::to_string(d.behavioural.size()) + ")",
       b_color},
      {LegendEntry::Kind::line,
       "non-behavioural (m = " + std::to_string(d.non_behavioural.size()) + ")",
       nb_color,
       {},
       true}};
  const double aw = width - left - right, ah = 0.62 * aw;
  const double height = top + ah + below + legend_height(legend.size(), 1) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  std::vector<double> all = d.behavioural;
  all.insert(all.end(), d.non_behavioural.begin(), d.non_behavioural.end());
  const auto [x0, x1] = padded_range(all);
  ax.set_limits(x0, x1, 0, 1);
  ax.draw_frame(d.xlabel, "cumulative fraction [\xE2\x88\x92]");
  ax.title(d.title);
  ax.clip();
  ax.polyline(ecdf_steps(d.behavioural, x0, x1), b_color, 1.1);
  ax.polyline(ecdf_steps(d.non_behavioural, x0, x1), nb_color, 1.1, true);
  ax.unclip();
  TextStyle ts = tick_style();
  ts.align = Align::left;
  ts.valign = VAlign::top;
  fig->text(left + 5, top + 4,
            "D = " + format_number(d.d, 3, false) + ", p = " + format_number(d.p, 2), ts);
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, 1);
  return fig;
}

std::unique_ptr<Figure> sobol_bars_plot(const SobolBarsData& d, double width, double scale) {
  const size_t k = d.names.size();
  std::vector<size_t> order(k);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return d.st[a] > d.st[b]; });
  const size_t shown = std::min(k, static_cast<size_t>(std::max(1, d.top)));
  const Color s_color = hex("#3b528b"), st_color = hex("#5ec962");
  const bool intervals = !d.s_lo.empty() || !d.st_lo.empty();
  std::vector<LegendEntry> legend = {{LegendEntry::Kind::patch, "S (main)", s_color, s_color},
                                     {LegendEntry::Kind::patch, "S_T (total)", st_color, st_color}};
  if (intervals) legend.push_back({LegendEntry::Kind::line, "95 % interval", kInk});
  double name_w = 0, h = 0;
  const double left_pad = 6;
  auto fig_probe = std::make_unique<Figure>(10, 10, 1);
  for (size_t i = 0; i < shown; ++i) {
    double w = 0;
    fig_probe->measure(d.names[order[i]], tick_style(), w, h);
    name_w = std::max(name_w, w);
  }
  const double left = left_pad + name_w + 6, top = 16, right = 12, below = 30;
  const double row = 13.0, aw = width - left - right, ah = row * shown;
  const double note_h = shown < k ? 11.0 : 0.0;
  const double height = top + ah + below + note_h + legend_height(legend.size(), 3) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  double hi = 1.0;
  for (size_t i = 0; i < k; ++i) {
    hi = std::max({hi, d.st_hi.empty() ? d.st[i] : d.st_hi[i], d.st[i], d.s[i],
                   d.s_hi.empty() ? d.s[i] : d.s_hi[i]});
  }
  double lo = 0.0;
  for (size_t i = 0; i < k; ++i) lo = std::min(lo, d.s_lo.empty() ? d.s[i] : d.s_lo[i]);
  lo = std::max(lo, -0.5);
  hi = std::min(hi, d.axis_max);
  Axes ax(*fig, Rect{left, top, aw, ah});
  ax.set_limits(lo < 0 ? std::floor(lo * 10) / 10 : 0.0, hi > 1 ? std::ceil(hi * 10) / 10 : 1.0, 0,
                static_cast<double>(shown));
  ax.hide_y_ticks();
  ax.draw_frame("Sobol index [\xE2\x88\x92]", "");
  ax.title(d.title);
  TextStyle ts = tick_style();
  ts.align = Align::right;
  ts.valign = VAlign::middle;
  ax.clip();
  for (size_t r = 0; r < shown; ++r) {
    const size_t i = order[r];
    const double yc = shown - r - 0.5;  // first row on top
    const auto bar = [&](double v, double y0, double y1, const Color& c) {
      ax.polyline({{0, y0}, {v, y0}, {v, y1}, {0, y1}}, c, 0.3, false, c, true);
    };
    bar(d.s[i], yc + 0.02, yc + 0.36, s_color);
    bar(d.st[i], yc - 0.36, yc - 0.02, st_color);
    const auto whisker = [&](double a, double b, double y) {
      ax.polyline({{a, y}, {b, y}}, kInk, 0.7);
      ax.polyline({{a, y - 0.09}, {a, y + 0.09}}, kInk, 0.7);
      ax.polyline({{b, y - 0.09}, {b, y + 0.09}}, kInk, 0.7);
    };
    if (!d.s_lo.empty()) whisker(d.s_lo[i], d.s_hi[i], yc + 0.19);
    if (!d.st_lo.empty()) whisker(d.st_lo[i], d.st_hi[i], yc - 0.19);
  }
  ax.polyline({{0, 0}, {0, static_cast<double>(shown)}}, kInk, 0.6);
  ax.unclip();
  // The axis stops at -0.5 and 1.5 (an index lies in [0, 1]; a sum of S_T can reach k): a bar or
  // interval cut there is marked at the edge with its value, so a clipped 2.3 does not read as
  // 1.5 (the sums chart drew sum S_T = 2.3 as a bar to the edge, unmarked).
  {
    TextStyle cs = tick_style();
    cs.size_pt = 5.6;
    cs.valign = VAlign::middle;
    const double xa = ax.x0(), xb = ax.x1();
    // A white box behind the value, so that it reads over the bar and the whisker.
    const auto label_box = [&](const std::string& t, double x, double y, bool right_aligned) {
      double w = 0, h = 0;
      fig->measure(t, cs, w, h);
      cairo_t* cr = fig->cr();
      cairo_rectangle(cr, right_aligned ? x - w - 1 : x - 1, y - 0.5 * h - 0.5, w + 2, h + 1);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_fill(cr);
    };
    for (size_t r = 0; r < shown; ++r) {
      const size_t i = order[r];
      const double yc = shown - r - 0.5;
      const auto mark = [&](double v, const std::vector<double>& lo, const std::vector<double>& hi,
                            double y) {
        const double top = hi.empty() ? v : std::max(v, hi[i]),
                     bottom = lo.empty() ? v : std::min(v, lo[i]);
        if (top > xb) {
          const std::string t = v > xb ? format_number(v, 3, false) + " \xE2\x96\xB8"
                                       : "to " + format_number(hi[i], 3, false) + " \xE2\x96\xB8";
          cs.align = Align::right;
          label_box(t, ax.px(xb) - 1.5, ax.py(y), true);
          fig->text(ax.px(xb) - 1.5, ax.py(y), t, cs);
        }
        if (bottom < xa) {
          const std::string t = v < xa ? "\xE2\x97\x82 " + format_number(v, 3, false)
                                       : "\xE2\x97\x82 to " + format_number(lo[i], 3, false);
          cs.align = Align::left;
          label_box(t, ax.px(xa) + 1.5, ax.py(y), false);
          fig->text(ax.px(xa) + 1.5, ax.py(y), t, cs);
        }
      };
      mark(d.s[i], d.s_lo, d.s_hi, yc + 0.19);
      mark(d.st[i], d.st_lo, d.st_hi, yc - 0.19);
    }
  }
  for (size_t r = 0; r < shown; ++r)
    fig->text(left - 4, ax.py(shown - r - 0.5), d.names[order[r]], ts);
  double y = top + ah + below;
  if (shown < k) {
    double rest_s = 0, rest_st = 0;
    for (size_t r = shown; r < k; ++r) {
      rest_s += d.s[order[r]];
      rest_st += d.st[order[r]];
    }
    TextStyle ns = tick_style();
    ns.color = kMarker;
    ns.valign = VAlign::top;
    fig->text(8, y,
              std::to_string(k - shown) + " other inputs: \xCE\xA3S = " + format_number(rest_s, 2) +
                  ", \xCE\xA3S_T = " + format_number(rest_st, 2),
              ns);
  }
  draw_legend(*fig, legend, 8, y + note_h, width - 12, 3);
  return fig;
}

std::unique_ptr<Figure> tree_diagram(const TreeDiagramData& d, double width, double scale) {
  // Lay the nodes out level by level: a node's x is the middle of the span its subtree gets,
  // the span shared between children by their number of drawn leaves.
  struct Placed {
    int node, depth;
    double x0, x1;
  };
  std::vector<Placed> placed;
  std::function<int(int, int)> leaves = [&](int i, int depth) -> int {
    const TreeDiagramNode& n = d.nodes[i];
    if (n.left < 0 || depth >= d.max_depth) return 1;
    return leaves(n.left, depth + 1) + leaves(n.right, depth + 1);
  };
  std::function<void(int, int, double, double)> place = [&](int i, int depth, double x0,
                                                            double x1) {
    placed.push_back({i, depth, x0, x1});
    const TreeDiagramNode& n = d.nodes[i];
    if (n.left < 0 || depth >= d.max_depth) return;
    const double l = leaves(n.left, depth + 1), r = leaves(n.right, depth + 1);
    const double xm = x0 + (x1 - x0) * l / (l + r);
    place(n.left, depth + 1, x0, xm);
    place(n.right, depth + 1, xm, x1);
  };
  if (d.nodes.empty()) return std::make_unique<Figure>(width, 40, scale);
  place(0, 0, 0, width);
  int depth_max = 0;
  for (const Placed& p : placed) depth_max = std::max(depth_max, p.depth);
  const double top = 22, level_h = 66, box_h = 42, legend_h = 26;
  const double height = top + level_h * depth_max + box_h + legend_h + 8;
  auto fig = std::make_unique<Figure>(width, height, scale);
  cairo_t* cr = fig->cr();
  TextStyle title = title_style();
  fig->text(6, 12, d.title, title);
  const int n_leaves = leaves(0, 0);
  const double box_w = std::min(118.0, width / std::max(1, n_leaves) - 6);
  std::vector<std::pair<double, double>> center(d.nodes.size(), {0, 0});
  for (const Placed& p : placed) center[p.node] = {(p.x0 + p.x1) / 2, top + p.depth * level_h};
  // Edges first, labelled "yes" (condition true, left) and "no".
  TextStyle es = tick_style();
  es.size_pt = 6.5;
  es.color = kMarker;
  es.align = Align::center;
  es.valign = VAlign::middle;
  for (const Placed& p : placed) {
    const TreeDiagramNode& n = d.nodes[p.node];
    if (n.left < 0 || p.depth >= d.max_depth) continue;
    for (int side = 0; side < 2; ++side) {
      const int c = side == 0 ? n.left : n.right;
      const auto [x0, y0] = center[p.node];
      const auto [x1, y1] = center[c];
      fig->set_color(Color{0.55, 0.56, 0.60, 1});
      cairo_set_line_width(cr, 0.8);
      cairo_move_to(cr, x0, y0 + box_h);
      cairo_line_to(cr, x1, y1);
      cairo_stroke(cr);
      fig->text((x0 + x1) / 2 + (side == 0 ? -9 : 9), (y0 + box_h + y1) / 2,
                side == 0 ? "yes" : "no", es);
    }
  }
  // Boxes: filled by the share of the class of interest (viridis, so the darkest boxes are
  // the ones with fewest behavioural runs), text in white or ink to keep contrast.
  for (const Placed& p : placed) {
    const TreeDiagramNode& n = d.nodes[p.node];
    const auto [x, y] = center[p.node];
    const Color fill = viridis(0.15 + 0.8 * n.behavioural_fraction);
    fig->set_color(fill);
    cairo_rectangle(cr, x - box_w / 2, y, box_w, box_h);
    cairo_fill_preserve(cr);
    fig->set_color(kInk);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
    const bool dark = n.behavioural_fraction < 0.55;
    TextStyle ts = tick_style();
    ts.size_pt = 6.8;
    ts.align = Align::center;
    ts.valign = VAlign::middle;
    ts.color = dark ? Color{1, 1, 1, 1} : kInk;
    const bool inner = n.left >= 0 && p.depth < d.max_depth;
    // Four short lines, so that eight leaves fit across a page: the split's input and its
    // threshold (or "leaf"), the runs, the share of the class of interest.
    if (inner) {
      const size_t cut = n.split.find(' ');
      fig->text(x, y + 8, "<b>" + n.split.substr(0, cut) + "</b>", ts);
      fig->text(x, y + 17, cut == std::string::npos ? "" : n.split.substr(cut + 1), ts);
    } else {
      fig->text(x, y + 12, "<b>leaf</b>", ts);
    }
    fig->text(x, y + 27, "n = " + std::to_string(n.n), ts);
    fig->text(x, y + 36, format_number(100 * n.behavioural_fraction, 3, false) + " %", ts);
  }
  // Colour key.
  const double ky = height - legend_h + 4;
  TextStyle ks = tick_style();
  ks.size_pt = 6.8;
  ks.valign = VAlign::middle;
  fig->text(8, ky + 5, "share " + d.class_name + ":", ks);
  for (int i = 0; i <= 4; ++i) {
    const double f = i / 4.0;
    fig->set_color(viridis(0.15 + 0.8 * f));
    cairo_rectangle(cr, 110 + i * 46, ky, 12, 10);
    cairo_fill(cr);
    fig->text(110 + i * 46 + 15, ky + 5, format_number(100 * f, 3, false) + " %", ks);
  }
  return fig;
}

std::unique_ptr<Figure> trend_plot(const TrendPlotData& d, double width, double scale) {
  const double left = 44, top = 16, right = 10, below = 30;
  const char* colors[] = {"#440154", "#21918c", "#3b528b", "#5ec962", "#fde725"};
  std::vector<LegendEntry> legend;
  for (size_t i = 0; i < d.lines.size(); ++i) {
    legend.push_back({LegendEntry::Kind::line, d.lines[i].label + " percentile: bins and fit",
                      hex(colors[i % 5])});
  }
  if (d.requirement_lo || d.requirement_hi)
    legend.push_back({LegendEntry::Kind::line, "requirement", kRequirement, {}, true});
  if (d.solved) legend.push_back({LegendEntry::Kind::patch, d.solved_label, kBand, kBand});
  const double aw = width - left - right, ah = 0.62 * aw;
  const double height = top + ah + below + legend_height(legend.size(), 1) + 4;
  auto fig = std::make_unique<Figure>(width, height, scale);
  Axes ax(*fig, Rect{left, top, aw, ah});
  std::vector<double> xs = d.scatter_x, ys = d.scatter_y;
  for (const TrendPlotLine& l : d.lines) {
    xs.insert(xs.end(), l.x.begin(), l.x.end());
    ys.insert(ys.end(), l.q.begin(), l.q.end());
  }
  if (d.requirement_lo) ys.push_back(*d.requirement_lo);
  if (d.requirement_hi) ys.push_back(*d.requirement_hi);
  const auto [x0, x1] = padded_range(xs);
  const auto [y0, y1] = padded_range(ys);
  ax.set_limits(x0, x1, y0, y1);
  ax.draw_frame(d.xlabel, d.ylabel);
  ax.title(d.title);
  ax.clip();
  if (d.solved) {
    const double a = std::max(x0, d.solved->first), b = std::min(x1, d.solved->second);
    ax.polyline({{a, y0}, {b, y0}, {b, y1}, {a, y1}}, Color{0, 0, 0, 0}, 0.1, false, kBand, true);
  }
  for (size_t i = 0; i < d.scatter_x.size() && i < d.scatter_y.size(); ++i) {
    ax.marker({d.scatter_x[i], d.scatter_y[i]}, 0.45, Color{0.55, 0.56, 0.6, 0.35},
              Color{0, 0, 0, 0});
  }
  for (const double* r : {d.requirement_lo ? &*d.requirement_lo : nullptr,
                          d.requirement_hi ? &*d.requirement_hi : nullptr}) {
    if (r) ax.polyline({{x0, *r}, {x1, *r}}, kRequirement, 0.9, true);
  }
  for (size_t i = 0; i < d.lines.size(); ++i) {
    const TrendPlotLine& l = d.lines[i];
    const Color c = hex(colors[i % 5]);
    if (l.x.empty()) continue;
    const double a = *std::min_element(l.x.begin(), l.x.end()),
                 b = *std::max_element(l.x.begin(), l.x.end());
    ax.polyline({{a, l.intercept + l.slope * a}, {b, l.intercept + l.slope * b}}, c, 1.0);
    for (size_t j = 0; j < l.x.size(); ++j) ax.marker({l.x[j], l.q[j]}, 1.8, c, Color{1, 1, 1, 1});
  }
  ax.unclip();
  draw_legend(*fig, legend, 8, top + ah + below, width - 12, 1);
  return fig;
}

}  // namespace apsis::report
