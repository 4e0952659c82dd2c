// report/plot/contour.h: iso-lines of a gridded field by marching squares, joined into
// polylines, for contour lines on heat maps (Pc thresholds, dilution boundaries).
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace apsis::report {

// The lines where z = level. z(i, j) is the value at (x[j], y[i]) (rows over y, columns over
// x); x and y increasing. Crossings are placed by linear interpolation along cell edges; a
// saddle cell is resolved by the value at its centre (the mean of its corners). Each polyline is
// a chain of points in (x, y) units, closed ones end where they start. NaN corners end a line.
std::vector<std::vector<Eigen::Vector2d>> contour_lines(const Eigen::MatrixXd& z,
                                                        const std::vector<double>& x,
                                                        const std::vector<double>& y, double level);

}  // namespace apsis::report
