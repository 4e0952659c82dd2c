#include "report/plot/axes.h"

#include <algorithm>
#include <cmath>

#include "report/plot/ticks.h"

namespace apsis::report {

namespace {
const Color kInk{0.13, 0.13, 0.16, 1};
const Color kGrid{0.88, 0.89, 0.91, 1};
}  // namespace

// Sizes as printed: the briefing draws figures 250 pt wide and lays two side by side at about
// that width, so these are the sizes on paper; 7.6 pt keeps tick and legend text at 7 pt or
// more even when a page's figure rows are shrunk to fit (markdown_layout's floor).
TextStyle tick_style() {
  TextStyle s;
  s.size_pt = 7.6;
  s.color = {0.25, 0.25, 0.3, 1};
  return s;
}
TextStyle label_style() {
  TextStyle s;
  s.size_pt = 8.0;
  s.color = kInk;
  return s;
}
TextStyle title_style() {
  TextStyle s;
  s.size_pt = 9.0;
  s.bold = true;
  s.color = kInk;
  return s;
}

void Axes::set_limits(double x0, double x1, double y0, double y1) {
  x0_ = x0;
  x1_ = x1 > x0 ? x1 : x0 + 1;
  y0_ = y0;
  y1_ = y1 > y0 ? y1 : y0 + 1;
}

void Axes::set_equal_aspect() {
  const double sx = area_.w / (x1_ - x0_), sy = area_.h / (y1_ - y0_);
  if (sx > sy) {
    const double half = 0.5 * area_.w / sy, mid = 0.5 * (x0_ + x1_);
    x0_ = mid - half;
    x1_ = mid + half;
  } else {
    const double half = 0.5 * area_.h / sx, mid = 0.5 * (y0_ + y1_);
    y0_ = mid - half;
    y1_ = mid + half;
  }
}

namespace {
// Candidate tick sets for one axis, most ticks first: nice numbers for about 6 down to 2 ticks
// (linear), or all log ticks, the decades, then every 2nd, 3rd, ... decade (log).
std::vector<std::vector<double>> tick_candidates(double lo, double hi, bool log) {
  std::vector<std::vector<double>> out;
  if (!log) {
    for (int target = 6; target >= 2; --target) {
      auto t = nice_ticks(lo, hi, target);
      if (t.empty()) continue;
      if (out.empty() || t != out.back()) out.push_back(std::move(t));
    }
    return out;
  }
  const auto all = log_ticks(lo, hi);
  if (all.empty()) return out;
  out.push_back(all);
  for (int stride = 1; stride <= 12; ++stride) {
    std::vector<double> t;
    for (double v : all) {
      const double k = std::log10(v);
      const long kr = std::lround(k);
      if (std::fabs(k - kr) < 1e-9 && kr % stride == 0) t.push_back(v);
    }
    if (t.size() >= 2 && t != out.back()) out.push_back(std::move(t));
  }
  return out;
}
}  // namespace

std::vector<double> Axes::x_ticks(std::vector<std::string>* labels_out) const {
  const auto candidates = tick_candidates(x0_, x1_, log_x_);
  const TextStyle ts = tick_style();
  std::vector<double> chosen;
  std::vector<std::string> chosen_labels;
  for (const auto& t : candidates) {
    const auto l = log_x_ ? log_tick_labels(t) : tick_labels(t);
    std::vector<double> w(t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      double h = 0;
      fig_.measure(l[i], ts, w[i], h);
    }
    // Neighbours' labels (centred on their ticks) keep a gap of a few points.
    bool fits = true;
    for (size_t i = 1; i < t.size() && fits; ++i) {
      fits = std::fabs(px(t[i]) - px(t[i - 1])) >= 0.5 * (w[i] + w[i - 1]) + 5.0;
    }
    chosen = t;
    chosen_labels = l;
    if (fits) break;
  }
  if (labels_out) *labels_out = chosen_labels;
  return chosen;
}

std::vector<double> Axes::y_ticks(std::vector<std::string>* labels_out) const {
  if (!y_ticks_) {
    if (labels_out) labels_out->clear();
    return {};
  }
  if (!custom_y_ticks_.empty()) {
    if (labels_out) *labels_out = custom_y_labels_;
    return custom_y_ticks_;
  }
  const auto candidates = tick_candidates(y0_, y1_, log_y_);
  const TextStyle ts = tick_style();
  std::vector<double> chosen;
  std::vector<std::string> chosen_labels;
  for (const auto& t : candidates) {
    const auto l = log_y_ ? log_tick_labels(t) : tick_labels(t);
    double w = 0, h = 0;
    if (!l.empty()) fig_.measure(l[0], ts, w, h);
    bool fits = true;
    for (size_t i = 1; i < t.size() && fits; ++i)
      fits = std::fabs(py(t[i]) - py(t[i - 1])) >= h + 2.0;
    chosen = t;
    chosen_labels = l;
    if (fits) break;
  }
  if (labels_out) *labels_out = chosen_labels;
  return chosen;
}

double Axes::y_tick_label_width() const {
  std::vector<std::string> labels;
  y_ticks(&labels);
  double wmax = 0;
  for (const auto& l : labels) {
    double w = 0, h = 0;
    fig_.measure(l, tick_style(), w, h);
    wmax = std::max(wmax, w);
  }
  return wmax;
}

void Axes::draw_frame(const std::string& xlabel, const std::string& ylabel) {
  cairo_t* cr = fig_.cr();
  std::vector<std::string> xl, yl;
  const auto xt = x_ticks(&xl);
  const auto yt = y_ticks(&yl);
  // Grid.
  cairo_set_line_width(cr, 0.5);
  fig_.set_color(kGrid);
  for (double t : xt) {
    cairo_move_to(cr, px(t), area_.y);
    cairo_line_to(cr, px(t), area_.y + area_.h);
  }
  for (double t : yt) {
    cairo_move_to(cr, area_.x, py(t));
    cairo_line_to(cr, area_.x + area_.w, py(t));
  }
  cairo_stroke(cr);
  // Frame and ticks.
  fig_.set_color(kInk);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, area_.x, area_.y, area_.w, area_.h);
  cairo_stroke(cr);
  TextStyle ts = tick_style();
  for (size_t i = 0; i < xt.size(); ++i) {
    cairo_move_to(cr, px(xt[i]), area_.y + area_.h);
    cairo_line_to(cr, px(xt[i]), area_.y + area_.h + 3);
    ts.align = Align::center;
    ts.valign = VAlign::top;
    fig_.text(px(xt[i]), area_.y + area_.h + 4.5, xl[i], ts);
  }
  double max_w = 0;
  for (size_t i = 0; i < yt.size(); ++i) {
    cairo_move_to(cr, area_.x, py(yt[i]));
    cairo_line_to(cr, area_.x - 3, py(yt[i]));
    ts.align = Align::right;
    ts.valign = VAlign::middle;
    max_w = std::max(max_w, fig_.text(area_.x - 5, py(yt[i]), yl[i], ts));
  }
  fig_.set_color(kInk);
  cairo_stroke(cr);
  TextStyle ls = label_style();
  ls.align = Align::center;
  ls.valign = VAlign::top;
  {
    // A long axis label ("initial attitude knowledge error about cross-range axis [deg]") ran
    // off the figure and lost its unit: shrink it to the figure's width (down to 6 pt), then
    // keep it inside the figure rather than centred under the axes.
    TextStyle xs = ls;
    double w = 0, h = 0;
    fig_.measure(xlabel, xs, w, h);
    const double room = fig_.width() - 8;
    if (w > room) {
      xs.size_pt = std::max(6.0, xs.size_pt * room / w);
      fig_.measure(xlabel, xs, w, h);
    }
    const double x = std::clamp(area_.x + area_.w / 2, 4 + w / 2, fig_.width() - 4 - w / 2);
    fig_.text(x, area_.y + area_.h + 15, xlabel, xs);
  }
  ls.angle_deg = 90;
  ls.valign = VAlign::bottom;
  fig_.text(area_.x - max_w - 9, area_.y + area_.h / 2, ylabel, ls);
}

void Axes::title(const std::string& markup) {
  TextStyle s = title_style();
  s.valign = VAlign::bottom;
  // 4.5 pt above the frame: the title's box then clears the top of a 16 pt margin.
  fig_.text(area_.x, area_.y - 4.5, markup, s);
}

void Axes::clip() {
  cairo_save(fig_.cr());
  cairo_rectangle(fig_.cr(), area_.x, area_.y, area_.w, area_.h);
  cairo_clip(fig_.cr());
}
void Axes::unclip() { cairo_restore(fig_.cr()); }

void Axes::polyline(const std::vector<Eigen::Vector2d>& pts, const Color& stroke, double width,
                    bool dashed, std::optional<Color> fill, bool closed) {
  if (pts.size() < 2) return;
  cairo_t* cr = fig_.cr();
  cairo_new_path(cr);
  cairo_move_to(cr, px(pts[0].x()), py(pts[0].y()));
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, px(pts[i].x()), py(pts[i].y()));
  if (closed) cairo_close_path(cr);
  if (fill) {
    fig_.set_color(*fill);
    cairo_fill_preserve(cr);
  }
  const double dash[2] = {4.0, 2.5};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
  cairo_set_line_width(cr, width);
  fig_.set_color(stroke);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void Axes::dashed_line(const std::vector<Eigen::Vector2d>& pts, const Color& stroke, double width,
                       const std::vector<double>& dash) {
  if (pts.size() < 2) return;
  cairo_t* cr = fig_.cr();
  cairo_new_path(cr);
  cairo_move_to(cr, px(pts[0].x()), py(pts[0].y()));
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, px(pts[i].x()), py(pts[i].y()));
  cairo_set_dash(cr, dash.data(), static_cast<int>(dash.size()), 0);
  cairo_set_line_width(cr, width);
  fig_.set_color(stroke);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void Axes::circle(const Eigen::Vector2d& c, double radius, const Color& stroke, double width,
                  std::optional<Color> fill) {
  cairo_t* cr = fig_.cr();
  cairo_new_path(cr);
  cairo_arc(cr, px(c.x()), py(c.y()), radius * scale_x(), 0, 2 * M_PI);
  if (fill) {
    fig_.set_color(*fill);
    cairo_fill_preserve(cr);
  }
  cairo_set_line_width(cr, width);
  fig_.set_color(stroke);
  cairo_stroke(cr);
}

void Axes::arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Color& color,
                 double width) {
  cairo_t* cr = fig_.cr();
  const double x0 = px(from.x()), y0 = py(from.y()), x1 = px(to.x()), y1 = py(to.y());
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len < 1e-6) return;
  const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
  const double head = std::min(7.0, 0.4 * len);
  fig_.set_color(color);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - ux * head * 0.8, y1 - uy * head * 0.8);
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - ux * head - uy * head * 0.4, y1 - uy * head + ux * head * 0.4);
  cairo_line_to(cr, x1 - ux * head + uy * head * 0.4, y1 - uy * head - ux * head * 0.4);
  cairo_close_path(cr);
  cairo_fill(cr);
}

void Axes::marker(const Eigen::Vector2d& p, double r, const Color& fill, const Color& edge) {
  cairo_t* cr = fig_.cr();
  cairo_new_path(cr);
  cairo_new_path(cr);
  cairo_arc(cr, px(p.x()), py(p.y()), r, 0, 2 * M_PI);
  fig_.set_color(fill);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 0.8);
  fig_.set_color(edge);
  cairo_stroke(cr);
}

namespace {
constexpr double kLegendRow = 11.5, kLegendKey = 16, kLegendPad = 4;

void legend_key(Figure& fig, const LegendEntry& e, double kx, double y) {
  cairo_t* cr = fig.cr();
  const double key = kLegendKey;
  cairo_new_path(cr);  // text leaves a current point; an arc would join it with a line
  switch (e.kind) {
    case LegendEntry::Kind::line: {
      const double dash[2] = {4.0, 2.5};
      if (!e.dash.empty()) {
        cairo_set_dash(cr, e.dash.data(), static_cast<int>(e.dash.size()), 0);
      } else {
        cairo_set_dash(cr, dash, e.dashed ? 2 : 0, 0);
      }
      if (e.halo) {
        cairo_set_line_width(cr, 2.6);
        fig.set_color(*e.halo);
        cairo_move_to(cr, kx, y);
        cairo_line_to(cr, kx + key, y);
        cairo_stroke(cr);
      }
      cairo_set_line_width(cr, 1.4);
      fig.set_color(e.color);
      cairo_move_to(cr, kx, y);
      cairo_line_to(cr, kx + key, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    }
    case LegendEntry::Kind::patch:
      cairo_rectangle(cr, kx + 3, y - 4, key - 6, 8);
      fig.set_color(e.fill);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.9);
      fig.set_color(e.color);
      cairo_stroke(cr);
      break;
    case LegendEntry::Kind::marker:
      cairo_arc(cr, kx + key / 2, y, 3.0, 0, 2 * M_PI);
      fig.set_color(e.fill);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.8);
      fig.set_color(e.color);
      cairo_stroke(cr);
      break;
    case LegendEntry::Kind::arrow:
      fig.set_color(e.color);
      cairo_set_line_width(cr, 1.2);
      cairo_move_to(cr, kx, y);
      cairo_line_to(cr, kx + key - 4, y);
      cairo_stroke(cr);
      cairo_move_to(cr, kx + key, y);
      cairo_line_to(cr, kx + key - 5, y - 2.5);
      cairo_line_to(cr, kx + key - 5, y + 2.5);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
  }
}

TextStyle legend_style() {
  TextStyle ts = tick_style();
  ts.color = kInk;
  ts.valign = VAlign::middle;
  return ts;
}
}  // namespace

double legend_height(size_t entries, int columns) {
  const size_t rows = (entries + columns - 1) / columns;
  return rows * kLegendRow;
}

namespace {
// Where a legend's columns start (offsets from its left edge [pt]) and whether its labels fit
// across `width`: equal columns when every label fits its share, else columns as wide as their
// labels with the spare room between them. A label with no entry to its right in its row may
// run on towards the legend's right edge.
struct LegendColumns {
  std::vector<double> x;
  bool fits = true;
};
LegendColumns legend_geometry(Figure& fig, const std::vector<LegendEntry>& entries, double width,
                              int columns) {
  LegendColumns out;
  const size_t n = entries.size(), cols = static_cast<size_t>(std::max(1, columns));
  const size_t rows = (n + cols - 1) / cols;
  const TextStyle ts = legend_style();
  std::vector<double> room(n);
  for (size_t i = 0; i < n; ++i) {
    double w = 0, h = 0;
    fig.measure(entries[i].label, ts, w, h);
    room[i] = kLegendKey + kLegendPad + w;
  }
  auto has_right = [&](size_t i) {
    const size_t col = i / rows, row = i % rows;
    return col + 1 < cols && (col + 1) * rows + row < n;
  };
  constexpr double gap = 8;
  std::vector<double> need(cols, 0);
  for (size_t i = 0; i < n; ++i) {
    if (has_right(i)) need[i / rows] = std::max(need[i / rows], room[i] + gap);
  }
  auto check = [&] {
    for (size_t i = 0; i < n; ++i) {
      const size_t col = i / rows;
      const double end = out.x[col] + room[i];
      if (has_right(i) ? end + gap > out.x[col + 1] + 1e-9 : end > width + 1e-9) return false;
    }
    return true;
  };
  out.x.resize(cols);
  for (size_t c = 0; c < cols; ++c) out.x[c] = c * width / cols;
  if (check()) return out;
  for (size_t c = 1; c < cols; ++c) out.x[c] = out.x[c - 1] + need[c - 1];
  double last = 0;
  for (size_t i = 0; i < n; ++i) last = std::max(last, out.x[i / rows] + room[i]);
  const double spare = width - last;
  if (spare > 0 && cols > 1) {
    // Towards the equal columns' starts, never left of where the labels need them.
    for (size_t c = 1; c < cols; ++c) {
      out.x[c] = std::max(out.x[c], std::min(out.x[c] + spare * c / (cols - 1), c * width / cols));
    }
  }
  out.fits = check();
  return out;
}
}  // namespace

int legend_columns(const std::vector<LegendEntry>& entries, double width, int max_columns) {
  // Measured on a scratch canvas: text metrics are unhinted, the same at every scale.
  Figure scratch(1, 1, 1);
  for (int c = max_columns; c > 1; --c) {
    if (legend_geometry(scratch, entries, width, c).fits) return c;
  }
  return 1;
}

double draw_legend(Figure& fig, const std::vector<LegendEntry>& entries, double x, double y,
                   double width, int columns) {
  const TextStyle ts = legend_style();
  const size_t rows = (entries.size() + columns - 1) / columns;
  const LegendColumns geo = legend_geometry(fig, entries, width, columns);
  for (size_t i = 0; i < entries.size(); ++i) {
    const size_t col = i / rows, row = i % rows;
    const double kx = x + geo.x[col], ky = y + row * kLegendRow + kLegendRow / 2;
    legend_key(fig, entries[i], kx, ky);
    fig.text(kx + kLegendKey + kLegendPad, ky, entries[i].label, ts);
  }
  return legend_height(entries.size(), columns);
}

void Axes::legend(const std::vector<LegendEntry>& entries, int corner) {
  if (entries.empty()) return;
  cairo_t* cr = fig_.cr();
  const TextStyle ts = legend_style();
  double wmax = 0, h = 0;
  for (const auto& e : entries) {
    double w = 0;
    fig_.measure(e.label, ts, w, h);
    wmax = std::max(wmax, w);
  }
  const double pad = 5;
  const double bw = pad * 2 + kLegendPad + kLegendKey + wmax;
  const double bh = pad * 2 + legend_height(entries.size(), 1);
  const double bx = corner == 0 ? area_.x + 6 : area_.x + area_.w - bw - 6, by = area_.y + 6;
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 0.5);
  cairo_set_source_rgba(cr, 0.7, 0.7, 0.74, 1);
  cairo_stroke(cr);
  draw_legend(fig_, entries, bx + pad, by + pad, bw - 2 * pad, 1);
}

}  // namespace apsis::report
