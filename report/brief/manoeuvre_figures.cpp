#include "report/brief/manoeuvre_figures.h"

#include <cmath>
#include <limits>

#include "compute/core/number_format.h"
#include "report/brief/json_read.h"
#include "report/plot/manoeuvre_plots.h"

namespace apsis::report {

std::unique_ptr<Figure> manoeuvre_figure(const nlohmann::json& t, double yellow, double red,
                                         double width_pt, double scale) {
  ManoeuvrePlotData d;
  for (const auto& v : t.at("lead_s")) d.lead_h.push_back(v.get<double>() / 3600);
  d.dv_mps = t.at("dv_mps").get<std::vector<double>>();
  const size_t nl = d.lead_h.size(), nd = d.dv_mps.size();
  // The JSON's rows are over lead, its columns over dv; the plot's rows are over dv.
  auto grid = [&](const char* key) {
    Eigen::MatrixXd m(nd, nl);
    const auto& rows = t.at(key);
    for (size_t il = 0; il < nl; ++il) {
      for (size_t id = 0; id < nd; ++id) {
        const auto& v = rows.at(il).at(id);
        m(id, il) = v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
      }
    }
    return m;
  };
  d.pc = grid("pc");
  d.pc_box = grid(t.contains("pc_combined") ? "pc_combined" : "pc_box");
  d.miss_m = grid("miss_m");
  d.direction = t.at("direction").get<std::string>();
  d.period_h = number_at(t, "period_s") / 3600;
  d.yellow = yellow;
  d.red = red;
  d.post = t.at("thresholds").at("post").get<double>();
  const auto& rec = t.at("recommended");
  if (rec.is_object()) {
    // Indices into the grid's axes (the plot marks lead_h[i_lead]).
    d.recommended_lead = static_cast<size_t>(integer_at(rec, "i_lead", 0, long(nl) - 1));
    d.recommended_dv = static_cast<size_t>(integer_at(rec, "i_dv", 0, long(nd) - 1));
  }
  // The brief's trade space has no --also secondaries, so the nominal box is the metric.
  const auto& nominal_box = t.at("nominal").at("pc_box");
  d.burn_needed = !(nominal_box.is_number() && nominal_box.get<double>() <= d.post);
  const auto& dead = t.at("deadline");
  if (dead.is_object()) d.deadline_lead_h = dead.at("lead_s").get<double>() / 3600;
  const auto& box = t.at("box");
  if (box.is_object()) {
    d.box_label = "box Kp " + compute::format_number(box.at("kp_lo").get<double>(), 2) + "\u2013" +
                  compute::format_number(box.at("kp_hi").get<double>(), 2) + ", Ks " +
                  compute::format_number(box.at("ks_lo").get<double>(), 2) + "\u2013" +
                  compute::format_number(box.at("ks_hi").get<double>(), 2);
  } else {
    d.box_label = "no realistic box: nominal covariances";
  }
  if (t.contains("pc_combined")) d.box_label += "; right map: combined risk of every event";
  return manoeuvre_trade_plot(d, width_pt, scale);
}

}  // namespace apsis::report
