// report/brief/scaled_pc_figures.h: the scaled-Pc and realism figures from compute's results
// (the Kp-Ks map, the Pc-versus-K curves, the KS plot, the event history), as the briefing's
// second page and `apsis dilution|realism|history --png` draw them.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>

#include "compute/history/event_history.h"
#include "compute/realism/scale_interval.h"
#include "compute/scaling/kp_ks_map.h"
#include "report/plot/figure.h"

namespace apsis::report {

// Each figure is drawn from the JSON form of its result (the Decision's parts: the contract
// between compute and report, so a stored decision draws the same pictures); the overloads on
// compute's structs are the same figure through to_json.
std::unique_ptr<Figure> kp_ks_map_figure(const nlohmann::json& map, double yellow, double red,
                                         double width_pt = 260, double scale = 4.0);
// curves: {"k", "pc_combined", "pc_primary", "pc_secondary"} (compute::ScaleCurves); map: for
// the maxima marked on them.
std::unique_ptr<Figure> pc_curves_figure(const nlohmann::json& curves, const nlohmann::json& map,
                                         double yellow, double red, double width_pt = 260,
                                         double scale = 4.0);
std::unique_ptr<Figure> ks_figure(const nlohmann::json& interval, double width_pt = 260,
                                  double scale = 4.0);
std::unique_ptr<Figure> history_figure(const nlohmann::json& history, double yellow, double red,
                                       double width_pt = 260, double scale = 4.0);
// The first page's Pc sparkline of a history (compute::to_json(EventHistory)).
std::unique_ptr<Figure> pc_trend_sparkline_figure(const nlohmann::json& history, double yellow,
                                                  double red, double width_pt = 500,
                                                  double scale = 4.0);

std::unique_ptr<Figure> kp_ks_map_figure(const compute::KpKsMap& map, double yellow, double red,
                                         double width_pt = 260, double scale = 4.0);
// Combined, primary-only and secondary-only Pc over [0.1, 10] with their maxima.
std::unique_ptr<Figure> pc_curves_figure(const compute::KpKsMap& map, double yellow, double red,
                                         double width_pt = 260, double scale = 4.0);
// The empirical CDFs for k = 1, k_hat (KS), and the interval's ends when consistent.
std::unique_ptr<Figure> ks_figure(const compute::ScaleInterval& r, double width_pt = 260,
                                  double scale = 4.0);
std::unique_ptr<Figure> history_figure(const compute::EventHistory& h, double yellow, double red,
                                       double width_pt = 260, double scale = 4.0);

}  // namespace apsis::report
