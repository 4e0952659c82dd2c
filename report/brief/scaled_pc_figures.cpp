#include "report/brief/scaled_pc_figures.h"

#include <cmath>

#include "compute/scaling/scaled_encounter.h"
#include "compute/stats/kolmogorov.h"
#include "report/plot/scaled_pc_plots.h"
#include "report/plot/ticks.h"

namespace apsis::report {

std::unique_ptr<Figure> kp_ks_map_figure(const compute::KpKsMap& m, double yellow, double red,
                                         double width, double scale) {
  ScaledPcMapData d;
  d.kp = m.kp;
  d.ks = m.ks;
  d.log_kp = m.spacing_kp == compute::AxisSpacing::log;
  d.log_ks = m.spacing_ks == compute::AxisSpacing::log;
  const long nx = static_cast<long>(m.kp.size()), ny = static_cast<long>(m.ks.size());
  d.pc.resize(ny, nx);
  d.dilution_sum.resize(ny, nx);
  for (long i = 0; i < ny; ++i) {
    for (long j = 0; j < nx; ++j) {
      // Pc underflowing to 0 keeps its log10 (the colour of the map's floor either way).
      d.pc(i, j) = m.pc_at(i, j);
      d.dilution_sum(i, j) = m.g_sum_at(i, j);
    }
  }
  for (const auto& p : m.ridge_ks_of_kp) d.ridge_ks_of_kp.push_back({p[0], p[1]});
  for (const auto& p : m.ridge_kp_of_ks) d.ridge_kp_of_ks.push_back({p[0], p[1]});
  d.yellow = yellow;
  d.red = red;
  if (m.box) {
    d.box = std::array<double, 4>{m.box->box.kp_lo, m.box->box.kp_hi, m.box->box.ks_lo, m.box->box.ks_hi};
    d.box_max = Eigen::Vector2d(m.box->max.kp, m.box->max.ks);
  }
  if (m.combined.k_star >= m.kp.front() && m.combined.k_star <= m.kp.back() &&
      m.combined.k_star >= m.ks.front() && m.combined.k_star <= m.ks.back()) {
    d.k_star = m.combined.k_star;
  }
  return scaled_pc_map_plot(d, width, scale);
}

std::unique_ptr<Figure> pc_curves_figure(const compute::KpKsMap& m, double yellow, double red,
                                         double width, double scale) {
  PcCurvesData d;
  d.yellow = yellow;
  d.red = red;
  PcCurve both, pri, sec;
  both.label = "both scaled (K = Kp = Ks)";
  pri.label = "primary only (Ks = 1)";
  sec.label = "secondary only (Kp = 1)";
  pri.color = "#440154";
  pri.dashed = true;
  sec.color = "#5ec962";
  for (int i = 0; i <= 160; ++i) {
    const double k = std::pow(10.0, -1.0 + 2.0 * i / 160);
    both.k.push_back(k);
    both.pc.push_back(compute::scaled_pc(m.encounter, k, k).pc);
    pri.k.push_back(k);
    pri.pc.push_back(compute::scaled_pc(m.encounter, k, 1).pc);
    sec.k.push_back(k);
    sec.pc.push_back(compute::scaled_pc(m.encounter, 1, k).pc);
  }
  auto mark = [](PcCurve& c, const compute::ScaleMaximum& x) {
    if (x.k_star >= 0.1 && x.k_star <= 10 && x.pc_max > 0) {
      c.k_star = x.k_star;
      c.pc_max = x.pc_max;
    }
  };
  mark(both, m.combined);
  mark(pri, m.primary);
  mark(sec, m.secondary);
  d.curves = {both, pri, sec};
  return pc_scale_curves_plot(d, width, scale);
}

std::unique_ptr<Figure> ks_figure(const compute::ScaleInterval& r, double width, double scale) {
  KsPlotData d;
  d.m2 = r.samples;
  d.nu = static_cast<int>(std::lround(r.nu));
  d.alpha = r.alpha;
  // The band is the KS statistic's, whatever test chose the interval: the plot shows distances
  // between CDFs, which is what KS measures.
  d.d_crit = compute::kolmogorov_critical_value(r.n, r.alpha);
  d.ks.push_back({"k = 1 (as stated)", 1.0});
  d.ks.push_back({"k\xCC\x82 (least D) = " + format_number(r.k_hat_ks, 3, false), r.k_hat_ks});
  if (r.consistent && std::isfinite(r.k_min) && std::isfinite(r.k_max)) {
    d.ks.push_back({"k min = " + format_number(r.k_min, 3, false), r.k_min});
    d.ks.push_back({"k max = " + format_number(r.k_max, 3, false), r.k_max});
  }
  return ks_plot(d, width, scale);
}

std::unique_ptr<Figure> history_figure(const compute::EventHistory& h, double yellow, double red,
                                       double width, double scale) {
  HistoryPlotData d;
  d.yellow = yellow;
  d.red = red;
  bool any_box = false;
  for (const auto& e : h.entries) any_box |= e.pc_box_max.has_value();
  for (const auto& e : h.entries) {
    d.days_to_tca.push_back(e.days_to_tca);
    d.pc.push_back(e.pc);
    if (any_box) d.pc_box_max.push_back(e.pc_box_max.value_or(e.pc));
    d.miss_m.push_back(e.miss_m);
    d.sigma_m.push_back(e.sigma_major_m);
  }
  return history_plot(d, width, scale);
}

}  // namespace apsis::report
