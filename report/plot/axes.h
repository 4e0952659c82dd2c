// report/plot/axes.h: a data rectangle on a Figure: limits, equal aspect, ticks, labels, grid,
// and the primitives plots draw in data units.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "report/plot/figure.h"

namespace apsis::report {

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;  // [pt], y down
};

struct LegendEntry {
  enum class Kind { line, patch, marker, arrow } kind = Kind::line;
  std::string label;  // Pango markup
  Color color;
  Color fill{0, 0, 0, 0};
  bool dashed = false;
  std::vector<double> dash{};  // a dash pattern [pt] (overrides `dashed`); lines only
  // Lines only: drawn over a wider line of this colour, as plots draw lines on colour maps.
  std::optional<Color> halo{};
};

class Axes {
 public:
  Axes(Figure& fig, Rect area) : fig_(fig), area_(area) {}

  void set_limits(double x0, double x1, double y0, double y1);
  // Logarithmic axes: data stay in their own units (limits and points > 0), the axis is spaced
  // in log10, ticks at decades (with 2 and 5 when the range is short) labelled 0.1, 1, 10 or
  // 10^k. Call before set_limits.
  void set_log(bool log_x, bool log_y) {
    log_x_ = log_x;
    log_y_ = log_y;
  }
  // Categorical y axes (bar charts) label their rows themselves: no y ticks, labels or grid.
  void hide_y_ticks() { y_ticks_ = false; }
  // Ticks of the caller's choosing on y (a warped axis: grid rows standing for their values),
  // at data coordinates `at` with their labels.
  void set_y_ticks(std::vector<double> at, std::vector<std::string> labels) {
    custom_y_ticks_ = std::move(at);
    custom_y_labels_ = std::move(labels);
  }
  // x grows to the left (e.g. days before an event, the event on the right).
  void set_reversed_x(bool reversed) { reversed_x_ = reversed; }
  // Widens one range so that a metre is as long on both axes (for geometry).
  void set_equal_aspect();
  double px(double x) const {
    const double f = (tx(x) - tx(x0_)) / (tx(x1_) - tx(x0_));
    return area_.x + (reversed_x_ ? 1 - f : f) * area_.w;
  }
  double py(double y) const {
    return area_.y + area_.h - (ty(y) - ty(y0_)) / (ty(y1_) - ty(y0_)) * area_.h;
  }
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double y0() const { return y0_; }
  double y1() const { return y1_; }
  double scale_x() const { return area_.w / (x1_ - x0_); }  // [pt per data unit]
  const Rect& area() const { return area_; }

  // The ticks draw_frame uses and their labels: as many as fit without their labels touching
  // (measured in the tick style), at most about six.
  std::vector<double> x_ticks(std::vector<std::string>* labels = nullptr) const;
  std::vector<double> y_ticks(std::vector<std::string>* labels = nullptr) const;
  // Width [pt] of the widest y tick label: what a left margin must hold besides the axis title.
  double y_tick_label_width() const;

  // Grid, frame, ticks, tick labels and axis labels (labels carry units, e.g. "[m]").
  void draw_frame(const std::string& xlabel, const std::string& ylabel);
  void title(const std::string& markup);

  void clip();
  void unclip();
  void polyline(const std::vector<Eigen::Vector2d>& pts, const Color& stroke, double width_pt,
                bool dashed = false, std::optional<Color> fill = std::nullopt, bool closed = false);
  // An open line with a dash pattern [pt] (empty: solid).
  void dashed_line(const std::vector<Eigen::Vector2d>& pts, const Color& stroke, double width_pt,
                   const std::vector<double>& dash);
  void circle(const Eigen::Vector2d& c, double radius, const Color& stroke, double width_pt,
              std::optional<Color> fill = std::nullopt);
  void arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Color& color,
             double width_pt);
  void marker(const Eigen::Vector2d& p, double radius_pt, const Color& fill, const Color& edge);
  // A legend box in the upper-left (corner 0) or upper-right (corner 1) of the axes.
  void legend(const std::vector<LegendEntry>& entries, int corner = 1);

 private:
  double tx(double x) const { return log_x_ ? std::log10(x) : x; }
  double ty(double y) const { return log_y_ ? std::log10(y) : y; }

  Figure& fig_;
  Rect area_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  bool log_x_ = false, log_y_ = false;
  bool y_ticks_ = true;
  std::vector<double> custom_y_ticks_;
  std::vector<std::string> custom_y_labels_;
  bool reversed_x_ = false;
};

// A legend without a box, in `columns` columns from (x, y) [pt] across `width`; returns its
// height [pt]. For legends outside the axes, where they cover no data.
double draw_legend(Figure& fig, const std::vector<LegendEntry>& entries, double x, double y,
                   double width, int columns);
// Height [pt] draw_legend would take.
double legend_height(size_t entries, int columns);
// The most columns, up to `max_columns`, in which the entries' labels fit across `width` [pt].
int legend_columns(const std::vector<LegendEntry>& entries, double width, int max_columns = 2);

// Text styles shared by every plot, so that figures look alike.
TextStyle tick_style();
TextStyle label_style();
TextStyle title_style();

}  // namespace apsis::report
