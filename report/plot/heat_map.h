// report/plot/heat_map.h: a grid of values drawn as a viridis image on an Axes, and its colour
// bar in whole decades: shared by the Kp-Ks map and the manoeuvre trade-space maps.
#pragma once
#include <Eigen/Dense>
#include <string>

#include "report/plot/axes.h"
#include "report/plot/figure.h"

namespace apsis::report {

// t in [0, 1] (clamped) at nodes evenly spaced on the axes' own spacing: row i at y_first +
// i (y_last - y_first) / (rows - 1), column j likewise on x. One pixel a node, scaled onto the
// axes and smoothed bilinearly; node centres sit on their coordinates. The caller clips.
void draw_heat_map(Figure& fig, const Axes& ax, const Eigen::ArrayXXd& t, double x_first,
                   double x_last, double y_first, double y_last);

// A vertical colour bar for [lo, hi] (a log10) at r, ticks at whole decades (every 2nd or 5th
// on long ranges), `label` along its right side; clipped_low marks the lowest tick "<=".
void colour_bar(Figure& fig, const Rect& r, double lo, double hi, const std::string& label,
                bool clipped_low);

}  // namespace apsis::report
