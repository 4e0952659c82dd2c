// report/plot/legend.h: the legend of a 3-D view's figure (the orbits view, the MAV ascent
// fan): rows of a colour sample and a text on a dark, half-transparent plate, readable over
// the globe and the sky alike.
#pragma once
#include <string>
#include <vector>

#include "report/plot/figure.h"

namespace apsis::report {

struct LegendRow {
  const float* rgb = nullptr;  // the sample's colour, 0..1 RGB (render's colour constants)
  std::string markup;          // Pango markup: plain names go through escape_markup
  // A line sample, or the orbits view's TCA marker (the primary's dot in a white ring).
  enum class Symbol { line, tca_marker } symbol = Symbol::line;
};

struct LegendLayout {
  double x = 4, y = 4;      // the plate's top left [pt]
  double row = 10.5;        // row pitch [pt]
  double sample = 14;       // length of a line sample [pt]
  double line_width = 1.6;  // [pt]
  double plate_width = 0;   // [pt]; 0 fits the widest text
};

// The plate's width [pt] (layout.plate_width, or fitted to the widest text).
double legend_width(Figure& fig, const std::vector<LegendRow>& rows, const TextStyle& style,
                    const LegendLayout& layout);

// Draws the legend; returns the plate's box [pt] (x0, y0, x1, y1), for labels to keep clear of.
DrawnText draw_legend(Figure& fig, const std::vector<LegendRow>& rows, const TextStyle& style,
                      const LegendLayout& layout = {});

}  // namespace apsis::report
