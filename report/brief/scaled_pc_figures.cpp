#include "report/brief/scaled_pc_figures.h"

#include <algorithm>
#include <cmath>

#include "compute/decision/decision.h"
#include "compute/stats/kolmogorov.h"
#include "report/brief/json_read.h"
#include "report/plot/scaled_pc_plots.h"
#include "report/plot/ticks.h"

namespace apsis::report {

std::unique_ptr<Figure> kp_ks_map_figure(const nlohmann::json& m, double yellow, double red,
                                         double width, double scale) {
  ScaledPcMapData d;
  d.kp = numbers(m.at("kp"));
  d.ks = numbers(m.at("ks"));
  d.log_kp = m.at("spacing").at("kp") == "log";
  d.log_ks = m.at("spacing").at("ks") == "log";
  const long nx = static_cast<long>(d.kp.size()), ny = static_cast<long>(d.ks.size());
  const nlohmann::json& pc = m.at("pc");
  // The grids' shape before sizing the matrices by the axes (a hostile file's axes of a million
  // nodes each would ask for 8 TB): rows over ks, each row over kp.
  for (const char* key : {"pc", "g_sum"}) {
    const nlohmann::json& rows = m.at(key);
    if (!rows.is_array() || rows.size() != d.ks.size()) {
      throw nlohmann::json::out_of_range::create(
          406, std::string(key) + ": expected " + std::to_string(ny) + " rows (one a ks node)",
          nullptr);
    }
    for (const auto& row : rows) (void)numbers_of_count(row, d.kp.size());
  }
  d.pc.resize(ny, nx);
  d.dilution_sum.resize(ny, nx);
  const nlohmann::json& g = m.at("g_sum");
  for (long i = 0; i < ny; ++i) {
    for (long j = 0; j < nx; ++j) {
      // Pc underflowing to 0 keeps its log10 (the colour of the map's floor either way).
      d.pc(i, j) = number_or_nan(pc.at(i).at(j));
      d.dilution_sum(i, j) = number_or_nan(g.at(i).at(j));
    }
  }
  for (const auto& p : m.at("ridges").at("ks_of_kp"))
    d.ridge_ks_of_kp.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  for (const auto& p : m.at("ridges").at("kp_of_ks"))
    d.ridge_kp_of_ks.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  d.yellow = yellow;
  d.red = red;
  const nlohmann::json& box = m.at("box");
  if (!box.is_null()) {
    d.box =
        std::array<double, 4>{box.at("kp").at(0).get<double>(), box.at("kp").at(1).get<double>(),
                              box.at("ks").at(0).get<double>(), box.at("ks").at(1).get<double>()};
    d.box_max = Eigen::Vector2d(box.at("at").at(0).get<double>(), box.at("at").at(1).get<double>());
  }
  const double k_star = number_at(m.at("combined"), "k_star");
  if (nx > 0 && ny > 0 && k_star >= d.kp.front() && k_star <= d.kp.back() &&
      k_star >= d.ks.front() && k_star <= d.ks.back()) {
    d.k_star = k_star;
  }
  return scaled_pc_map_plot(d, width, scale);
}

std::unique_ptr<Figure> pc_curves_figure(const nlohmann::json& c, const nlohmann::json& m,
                                         double yellow, double red, double width, double scale) {
  PcCurvesData d;
  d.yellow = yellow;
  d.red = red;
  PcCurve both, pri, sec;
  both.label = "both scaled (K = Kp = Ks)";
  pri.label = "primary only (Ks = 1)";
  sec.label = "secondary only (Kp = 1)";
  both.k = pri.k = sec.k = numbers(c.at("k"));
  // Each curve's values over the one K axis.
  both.pc = numbers_of_count(c.at("pc_combined"), both.k.size());
  pri.pc = numbers_of_count(c.at("pc_primary"), both.k.size());
  sec.pc = numbers_of_count(c.at("pc_secondary"), both.k.size());
  // Every maximum is passed on: one outside the plotted K range is noted at the edge.
  auto mark = [&](PcCurve& curve, const nlohmann::json& x) {
    const double k = number_at(x, "k_star"), p = number_at(x, "pc_max");
    if (k > 0 && p > 0) {
      curve.k_star = k;
      curve.pc_max = p;
    }
  };
  mark(both, m.at("combined"));
  mark(pri, m.at("primary"));
  mark(sec, m.at("secondary"));
  d.curves = {both, pri, sec};
  return pc_scale_curves_plot(d, width, scale);
}

std::unique_ptr<Figure> ks_figure(const nlohmann::json& r, double width, double scale) {
  KsPlotData d;
  d.m2 = numbers(r.at("samples"));
  d.nu = static_cast<int>(integer_at(r, "nu", 1, 1000));  // chi-square degrees of freedom
  d.alpha = r.at("alpha").get<double>();
  // The band is the KS statistic's, whatever test chose the interval: the plot shows distances
  // between CDFs, which is what KS measures.
  d.d_crit = compute::kolmogorov_critical_value(
      static_cast<int>(integer_at(r, "n", 1, std::max<long long>(1, d.m2.size()))), d.alpha);
  const double k_hat = number_at(r, "k_hat_ks");
  const double k_min = number_at(r, "k_min"), k_max = number_at(r, "k_max");
  d.ks.push_back({"k = 1 (as stated)", 1.0});
  d.ks.push_back({"k\xCC\x82 (least D) = " + format_number(k_hat, 3, false), k_hat});
  if (r.at("consistent").get<bool>() && std::isfinite(k_min) && std::isfinite(k_max)) {
    d.ks.push_back({"k min = " + format_number(k_min, 3, false), k_min});
    d.ks.push_back({"k max = " + format_number(k_max, 3, false), k_max});
  }
  return ks_plot(d, width, scale);
}

namespace {
HistoryPlotData history_data(const nlohmann::json& h, double yellow, double red) {
  HistoryPlotData d;
  d.yellow = yellow;
  d.red = red;
  bool any_box = false;
  for (const auto& e : h.at("cdms")) any_box |= e.at("pc_box_max").is_number();
  for (const auto& e : h.at("cdms")) {
    d.days_to_tca.push_back(number_at(e, "days_to_tca"));
    d.pc.push_back(number_at(e, "pc"));
    if (any_box) {
      d.pc_box_max.push_back(e.at("pc_box_max").is_number() ? number_at(e, "pc_box_max")
                                                            : number_at(e, "pc"));
    }
    d.miss_m.push_back(number_at(e, "miss_m"));
    d.sigma_m.push_back(number_at(e, "sigma_major_m"));
  }
  return d;
}
}  // namespace

std::unique_ptr<Figure> history_figure(const nlohmann::json& h, double yellow, double red,
                                       double width, double scale) {
  return history_plot(history_data(h, yellow, red), width, scale);
}

std::unique_ptr<Figure> pc_trend_sparkline_figure(const nlohmann::json& h, double yellow,
                                                  double red, double width, double scale) {
  const HistoryPlotData d = history_data(h, yellow, red);
  const std::string direction = h.at("trend").at("direction").get<std::string>();
  const std::string title = "Pc of " + std::to_string(d.pc.size()) +
                            " CDMs, days before TCA: " + escape_markup(direction);
  return pc_trend_sparkline(d, title, width, scale);
}

// ---- the same figures from compute's structs --------------------------------------------

std::unique_ptr<Figure> kp_ks_map_figure(const compute::KpKsMap& map, double yellow, double red,
                                         double width, double scale) {
  return kp_ks_map_figure(compute::to_json(map), yellow, red, width, scale);
}

std::unique_ptr<Figure> pc_curves_figure(const compute::KpKsMap& map, double yellow, double red,
                                         double width, double scale) {
  const compute::ScaleCurves c = compute::scale_curves(map.encounter);
  const nlohmann::json curves = {{"k", c.k},
                                 {"pc_combined", c.pc_combined},
                                 {"pc_primary", c.pc_primary},
                                 {"pc_secondary", c.pc_secondary}};
  return pc_curves_figure(curves, compute::to_json(map), yellow, red, width, scale);
}

std::unique_ptr<Figure> ks_figure(const compute::ScaleInterval& r, double width, double scale) {
  return ks_figure(compute::to_json(r), width, scale);
}

std::unique_ptr<Figure> history_figure(const compute::EventHistory& h, double yellow, double red,
                                       double width, double scale) {
  return history_figure(compute::to_json(h), yellow, red, width, scale);
}

}  // namespace apsis::report
