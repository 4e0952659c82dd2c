// report/plot/manoeuvre_plots.h: the collision-avoidance trade space (spec 5.4): heat maps of
// log10 Pc' and log10 Pc'_box over burn lead time and delta-v with the threshold contours and
// miss-distance contours, the recommended burn and the decision deadline marked; below, Pc' and
// Pc'_box against lead time for the recommended delta-v.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "report/plot/figure.h"

namespace apsis::report {

struct ManoeuvrePlotData {
  std::vector<double> lead_h;  // burn lead times before TCA, increasing [h]
  std::vector<double> dv_mps;  // delta-v along the direction, increasing (signed) [m/s]
  // Rows over dv, columns over lead (z(i, j) at dv[i], lead[j]) [-] and [m]; NaN: not computed.
  Eigen::MatrixXd pc, pc_box, miss_m;
  std::string direction = "T";  // "T", "R", "N", "best" (then dv is |dv|), "x,y,z"
  double period_h = 0;          // the primary's orbital period, for the subtitle [h]
  double yellow = 1e-7, red = 1e-4, post = 1e-5;           // contour levels [-]
  std::optional<size_t> recommended_lead, recommended_dv;  // grid node of the recommended burn
  std::optional<double> deadline_lead_h;                   // the latest feasible burn [h]
  bool burn_needed = true;  // false: the event is at or below the target without a burn
  std::string box_label;    // "box Kp 0.7-1.4, Ks 0.8-1.9" or "no box: nominal covariances"
};

// A figure `width_pt` wide.
std::unique_ptr<Figure> manoeuvre_trade_plot(const ManoeuvrePlotData& d, double width_pt = 500,
                                             double scale = 4.0);

}  // namespace apsis::report
