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

// What the plot chose to show, for tests and callers that explain the figure.
struct EncounterPlaneLayout {
  bool km = false;            // axes in kilometres (ranges of 5 km and more)
  bool disk_to_scale = true;  // false: a locator ring marks the disk on the main axes
  bool inset = false;         // a zoomed inset shows the disk, the miss vector and both objects
  double axes_x = 0, axes_y = 0, axes_w = 0, axes_h = 0;  // main axes [pt], y down
  double inset_x = 0, inset_y = 0, inset_w = 0;           // the inset's square [pt]
  double inset_disk_radius_pt = 0;                        // the disk as drawn in the inset [pt]
  double inset_scale_bar_m = 0;  // length the inset's scale bar stands for [m]
};

// Draws the plot on a new figure `width_pt` wide (rasterised at `scale` px a point); its height
// follows the shape of the 3-sigma ellipse (equal scales), with the legend below the axes. When
// the disk and the miss vector would span less than about 10 pt on the main axes (a covariance
// far larger than the miss), a zoomed inset with its own scale bar shows them.
std::unique_ptr<Figure> encounter_plane_plot(const EncounterPlaneData& d, double width_pt = 250,
                                             double scale = 4.0,
                                             EncounterPlaneLayout* layout = nullptr);

}  // namespace apsis::report
