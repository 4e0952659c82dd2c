// report/plot/encounter_plane_plot.h: the encounter plane at TCA: the combined covariance's 1, 2
// and 3-sigma ellipses around the secondary's mean position, the hard-body disk around the
// primary, the miss vector; equal-scale axes in metres.
#pragma once
#include <memory>
#include <string>

#include "compute/core/types.h"
#include "report/plot/figure.h"

namespace apsis::report {

struct EncounterPlaneData {
  compute::Vector2d miss;  // secondary minus primary in the plane [m]
  compute::Matrix2d cov;   // combined position covariance in the plane [m^2]
  double hbr_m = 0;        // [m]
  std::string x_label = "horizontal, \xE2\x9F\x82 relative velocity [m]";
  std::string y_label = "radial (projected) [m]";
};

// Draws the plot on a new figure `width_pt` wide (rasterised at `scale` px a point); its height
// follows the shape of the 3-sigma ellipse (equal scales), with the legend below the axes.
std::unique_ptr<Figure> encounter_plane_plot(const EncounterPlaneData& d, double width_pt = 250,
                                             double scale = 4.0);

}  // namespace apsis::report
