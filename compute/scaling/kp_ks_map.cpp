#include "compute/scaling/kp_ks_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compute/core/input_error.h"

namespace apsis::compute {
namespace {

constexpr double kLn10 = 2.30258509299404568402;

double axis_value(double lo, double hi, int i, int n, AxisSpacing s) {
  if (i == 0) return lo;
  if (i == n - 1) return hi;
  const double t = static_cast<double>(i) / (n - 1);
  // In log10 so that decades land exactly (0.1..10 with an odd count puts 1 on a node exactly).
  return s == AxisSpacing::log
             ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi) - std::log10(lo)))
             : lo + t * (hi - lo);
}

void check_box(const RealisticBox& b) {
  const bool ok = std::isfinite(b.kp_lo) && std::isfinite(b.kp_hi) && std::isfinite(b.ks_lo) &&
                  std::isfinite(b.ks_hi) && b.kp_lo > 0 && b.ks_lo > 0 && b.kp_lo <= b.kp_hi &&
                  b.ks_lo <= b.ks_hi;
  if (!ok) {
    throw InputError("", 0, "box",
                     "the realistic box needs finite sigma factors 0 < lo <= hi on both axes");
  }
}

double pc_of(const ScaledEncounter& enc, double kp, double ks) {
  const PcGradient g = pc_gradient(enc.miss, scaled_covariance(enc, kp, ks), enc.hbr);
  return std::isnan(g.pc) ? 0.0 : g.pc;
}

// Coordinate ascent (sign +1) or descent (-1) from `p` inside the box: alternately the bounded
// 1-D optimum over Kp at fixed Ks (A = Kp^2 Ap + Ks^2 As) and over Ks at fixed Kp, accepted only
// when it improves, until a round gains less than 1e-13 relative. The surface is smooth and the
// start is the best of a fine grid over the box, so the optimum found is at least that node.
KpKsPoint refine_in_box(const ScaledEncounter& enc, const RealisticBox& b, KpKsPoint p,
                        double sign) {
  for (int round = 0; round < 40; ++round) {
    const double before = p.pc;
    for (int axis = 0; axis < 2; ++axis) {
      const bool along_kp = axis == 0;
      const double lo = along_kp ? b.kp_lo : b.ks_lo, hi = along_kp ? b.kp_hi : b.ks_hi;
      if (!(hi > lo)) continue;
      const Matrix2d a_scaled = along_kp ? enc.cov_primary : enc.cov_secondary;
      const Matrix2d a_fixed = along_kp ? Matrix2d(p.ks * p.ks * enc.cov_secondary)
                                        : Matrix2d(p.kp * p.kp * enc.cov_primary);
      const ScaleMaximum m =
          sign > 0 ? maximize_over_scale(enc.miss, a_scaled, a_fixed, enc.hbr, lo, hi, 9)
                   : minimize_over_scale(enc.miss, a_scaled, a_fixed, enc.hbr, lo, hi, 9);
      if (!std::isfinite(m.k_star)) continue;
      const double k = std::clamp(m.k_star, lo, hi);
      const double v = pc_of(enc, along_kp ? k : p.kp, along_kp ? p.ks : k);
      if (sign * (v - p.pc) > 0) {
        (along_kp ? p.kp : p.ks) = k;
        p.pc = v;
      }
    }
    if (!(sign * (p.pc - before) > 1e-13 * std::fabs(before))) break;
  }
  return p;
}

nlohmann::json grid_json(const KpKsMap& m, const std::vector<double>& v) {
  nlohmann::json rows = nlohmann::json::array();
  for (size_t r = 0; r < m.ks.size(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (size_t c = 0; c < m.kp.size(); ++c) {
      const double x = v[m.index(r, c)];
      if (std::isfinite(x)) {
        row.push_back(x);
      } else {
        row.push_back(nullptr);
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json max_json(const ScaleMaximum& m) {
  return {{"k_star", number(m.k_star)},
          {"pc_max", m.pc_max},
          {"log10_pc_max", number(m.log10_pc_max)},
          {"at_bound", m.at_bound}};
}

nlohmann::json sweep_json(const DilutionSweep& s) {
  return {{"pc_one", s.pc_one},
          {"diluted", s.diluted},
          {"pc_max", number(s.pc_max)},
          {"sf_max", number(s.sf_max)},
          {"converged", s.converged},
          {"iterations", s.iterations},
          {"sf", s.sf},
          {"pc", s.pc}};
}

const char* spacing_name(AxisSpacing s) { return s == AxisSpacing::log ? "log" : "linear"; }

nlohmann::json matrix_json(const Matrix2d& m) { return {{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}}; }

}  // namespace

std::vector<double> scale_axis_values(const ScaleAxis& a) {
  if (a.n < 2 || a.n > 512) throw InputError("", 0, "grid", "a map axis needs 2..512 nodes");
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || !(a.hi > a.lo) ||
      (a.spacing == AxisSpacing::log && !(a.lo > 0)) || a.lo < 0) {
    throw InputError("", 0, "grid",
                     "a map axis needs finite sigma factors lo < hi, lo > 0 on a log axis and "
                     "lo >= 0 on a linear one");
  }
  std::vector<double> v(a.n);
  for (int i = 0; i < a.n; ++i) v[i] = axis_value(a.lo, a.hi, i, a.n, a.spacing);
  return v;
}

void fill_kp_ks_grid(const ScaledEncounter& enc, KpKsMap& map) {
  const size_t nkp = map.kp.size(), nks = map.ks.size(), n = nkp * nks;
  map.pc.assign(n, 0);
  map.log10_pc.assign(n, 0);
  map.g_p.assign(n, 0);
  map.g_s.assign(n, 0);
  map.flags.assign(n, 0);
  map.adaptive_nodes = 0;
  for (size_t r = 0; r < nks; ++r) {
    const double ks2 = map.ks[r] * map.ks[r];
    const Matrix2d as = ks2 * enc.cov_secondary;
    for (size_t c = 0; c < nkp; ++c) {
      const double kp2 = map.kp[c] * map.kp[c];
      const Matrix2d ap = kp2 * enc.cov_primary;
      const PcGradient g = pc_gradient(enc.miss, ap + as, enc.hbr);
      const size_t i = r * nkp + c;
      map.pc[i] = g.pc;
      map.log10_pc[i] = g.log_pc / kLn10;
      // d ln Pc / d ln K_k = 2 tr(G K_k^2 A_k).
      const double gp = 2 * g.dlnpc_dcov.cwiseProduct(ap).sum();
      const double gs = 2 * g.dlnpc_dcov.cwiseProduct(as).sum();
      map.g_p[i] = gp;
      map.g_s[i] = gs;
      map.flags[i] =
          static_cast<uint8_t>((gp < 0 ? 1 : 0) | (gs < 0 ? 2 : 0) | (gp + gs < 0 ? 4 : 0));
      if (!g.fast) ++map.adaptive_nodes;
    }
  }
}

BoxSummary summarize_box(const ScaledEncounter& enc, const RealisticBox& b, AxisSpacing spacing,
                         int cells) {
  check_box(b);
  if (cells < 4 || cells > 1024) throw InputError("", 0, "box_cells", "box_cells must be 4..1024");
  BoxSummary s;
  s.box = b;
  // Candidates: a 33 x 33 grid over B in the map's spacing, edges and corners included.
  constexpr int kSub = 33;
  KpKsPoint best{b.kp_lo, b.ks_lo, -1}, worst{b.kp_lo, b.ks_lo, 2};
  for (int i = 0; i < kSub; ++i) {
    const double ks = b.ks_hi > b.ks_lo ? axis_value(b.ks_lo, b.ks_hi, i, kSub, spacing) : b.ks_lo;
    for (int j = 0; j < kSub; ++j) {
      const double kp =
          b.kp_hi > b.kp_lo ? axis_value(b.kp_lo, b.kp_hi, j, kSub, spacing) : b.kp_lo;
      const double v = pc_of(enc, kp, ks);
      if (v > best.pc) best = {kp, ks, v};
      if (v < worst.pc) worst = {kp, ks, v};
    }
  }
  s.max = refine_in_box(enc, b, best, 1.0);
  s.min = refine_in_box(enc, b, worst, -1.0);
  // Flag fractions: midpoints of cells x cells equal cells (in log K for a log map).
  int n1p = 0, n1s = 0, n2 = 0;
  auto mid = [&](double lo, double hi, int i) {
    const double t = (i + 0.5) / cells;
    return spacing == AxisSpacing::log ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo)))
                                       : lo + t * (hi - lo);
  };
  for (int i = 0; i < cells; ++i) {
    const double ks = mid(b.ks_lo, b.ks_hi, i);
    for (int j = 0; j < cells; ++j) {
      const ScaledPcPoint p = scaled_pc_point(enc, mid(b.kp_lo, b.kp_hi, j), ks);
      n1p += p.d1p;
      n1s += p.d1s;
      n2 += p.d2;
    }
  }
  const double total = static_cast<double>(cells) * cells;
  s.fraction_d1p = n1p / total;
  s.fraction_d1s = n1s / total;
  s.fraction_d2 = n2 / total;
  // The one-factor lines inside B.
  const double dlo = std::max(b.kp_lo, b.ks_lo), dhi = std::min(b.kp_hi, b.ks_hi);
  if (dlo <= dhi) {
    s.combined = maximize_over_scale(enc.miss, enc.cov_primary + enc.cov_secondary,
                                     Matrix2d::Zero(), enc.hbr, dlo, dhi);
  }
  if (b.ks_lo <= 1 && 1 <= b.ks_hi) {
    s.primary = maximize_over_scale(enc.miss, enc.cov_primary, enc.cov_secondary, enc.hbr, b.kp_lo,
                                    b.kp_hi);
  }
  if (b.kp_lo <= 1 && 1 <= b.kp_hi) {
    s.secondary = maximize_over_scale(enc.miss, enc.cov_secondary, enc.cov_primary, enc.hbr,
                                      b.ks_lo, b.ks_hi);
  }
  return s;
}

KpKsMap kp_ks_map(const ScaledEncounter& enc, const KpKsMapOptions& o) {
  if (!(o.threshold > 0 && o.threshold <= 1)) {
    throw InputError("", 0, "threshold", "the action threshold must be in (0, 1]");
  }
  if (!(o.factor_lo > 0) || !(o.factor_hi > o.factor_lo) || !std::isfinite(o.factor_hi)) {
    throw InputError("", 0, "factor range", "the one-factor range needs 0 < lo < hi < inf");
  }
  if (o.box) check_box(*o.box);
  KpKsMap m;
  m.encounter = enc;
  m.kp = scale_axis_values(o.kp);
  m.ks = scale_axis_values(o.ks);
  m.spacing_kp = o.kp.spacing;
  m.spacing_ks = o.ks.spacing;
  m.threshold = o.threshold;
  m.factor_lo = o.factor_lo;
  m.factor_hi = o.factor_hi;
  fill_kp_ks_grid(enc, m);

  m.nominal = scaled_pc_point(enc, 1, 1);
  m.nominal.pc = scaled_pc(enc, 1, 1).pc;  // the reference method's value for the headline
  m.combined = max_combined(enc, o.factor_lo, o.factor_hi);
  m.primary = max_primary(enc, o.factor_lo, o.factor_hi);
  m.secondary = max_secondary(enc, o.factor_lo, o.factor_hi);
  m.d3 = dilution_max_pc(enc, o.d3_mode, o.d3);

  if (o.box) {
    const RealisticBox& b = *o.box;
    BoxSummary s = summarize_box(enc, b, o.kp.spacing, o.box_cells);
    // No grid node inside B may beat the box's extremes: start again from one that does.
    KpKsPoint best_node = s.max, worst_node = s.min;
    for (size_t r = 0; r < m.ks.size(); ++r) {
      if (m.ks[r] < b.ks_lo || m.ks[r] > b.ks_hi) continue;
      for (size_t c = 0; c < m.kp.size(); ++c) {
        if (m.kp[c] < b.kp_lo || m.kp[c] > b.kp_hi) continue;
        const double v = m.pc_at(r, c);
        if (v > best_node.pc) best_node = {m.kp[c], m.ks[r], v};
        if (v < worst_node.pc) worst_node = {m.kp[c], m.ks[r], v};
      }
    }
    if (best_node.pc > s.max.pc) s.max = refine_in_box(enc, b, best_node, 1.0);
    if (worst_node.pc < s.min.pc) s.min = refine_in_box(enc, b, worst_node, -1.0);
    m.box = s;
  }
  m.d4.threshold = o.threshold;
  m.d4.basis = m.box ? "box" : "combined sweep";
  m.d4.sup = m.box ? m.box->max.pc : m.combined.pc_max;
  m.d4.diluted = m.nominal.pc < o.threshold && m.d4.sup >= o.threshold;

  if (o.ridges) {
    // For each grid line, the best node, refined between its neighbours by the 1-D search.
    // along_ks: the ridge Ks*(Kp) (a maximum over Ks on each Kp column); else Kp*(Ks).
    auto ridge = [&](bool along_ks) {
      const std::vector<double>& fixed = along_ks ? m.kp : m.ks;
      const std::vector<double>& free = along_ks ? m.ks : m.kp;
      const Matrix2d& a_free = along_ks ? enc.cov_secondary : enc.cov_primary;
      const Matrix2d& a_fixed = along_ks ? enc.cov_primary : enc.cov_secondary;
      auto at = [&](size_t f, size_t v) {
        return m.log10_pc[along_ks ? m.index(v, f) : m.index(f, v)];
      };
      std::vector<std::array<double, 2>>& out = along_ks ? m.ridge_ks_of_kp : m.ridge_kp_of_ks;
      const size_t nfree = free.size();
      for (size_t f = 0; f < fixed.size(); ++f) {
        size_t best = 0;
        for (size_t v = 1; v < nfree; ++v) {
          if (at(f, v) > at(f, best)) best = v;
        }
        double k = free[best];
        const double lo = free[best > 0 ? best - 1 : 0], hi = free[std::min(best + 1, nfree - 1)];
        if (lo > 0) {
          const ScaleMaximum s = maximize_over_scale(
              enc.miss, a_free, fixed[f] * fixed[f] * a_fixed, enc.hbr, lo, hi, 3);
          if (std::isfinite(s.k_star)) k = s.k_star;
        }
        out.push_back(along_ks ? std::array<double, 2>{fixed[f], k}
                               : std::array<double, 2>{k, fixed[f]});
      }
    };
    ridge(true);
    ridge(false);
  }
  return m;
}

// Field list (the contract with the report layer):
//   pc_nominal, log10_pc_nominal, threshold, d1p, d1s, d2 (flags at (1, 1)),
//   nominal {pc, g_p, g_s, dpc_dkp, dpc_dks, d1p, d1s, d2},
//   encounter {miss [m], cov_primary, cov_secondary [m^2], hbr [m]},
//   spacing {kp, ks} ("log" | "linear"), kp, ks (axes), layout,
//   pc, log10_pc, g_p, g_s, g_sum, flags (grids: rows over ks, each row over kp),
//   flag_bits {d1p: 1, d1s: 2, d2: 4}, adaptive_nodes,
//   combined, primary, secondary {k_star, pc_max, log10_pc_max, at_bound}, factor_range,
//   d3 {mode, code, pc_max, sf_max, pc_one, primary, secondary (sweeps: pc_one, diluted, pc_max,
//       sf_max, converged, iterations, sf, pc)},
//   box (null without one) {kp [lo, hi], ks [lo, hi], pc_max, at [kp, ks], pc_min, at_min,
//       fraction_d1p, fraction_d1s, fraction_d2, combined, primary, secondary (null off B)},
//   d4 {diluted, threshold, sup, basis},
//   ridges {ks_of_kp, kp_of_ks} (arrays of [kp, ks]).
nlohmann::json to_json(const KpKsMap& m) {
  nlohmann::json j;
  j["pc_nominal"] = m.nominal.pc;
  j["log10_pc_nominal"] = number(m.nominal.log10_pc);
  j["threshold"] = m.threshold;
  j["d1p"] = m.nominal.d1p;
  j["d1s"] = m.nominal.d1s;
  j["d2"] = m.nominal.d2;
  j["nominal"] = {{"pc", m.nominal.pc},           {"g_p", m.nominal.g_p},
                  {"g_s", m.nominal.g_s},         {"dpc_dkp", m.nominal.dpc_dkp},
                  {"dpc_dks", m.nominal.dpc_dks}, {"d1p", m.nominal.d1p},
                  {"d1s", m.nominal.d1s},         {"d2", m.nominal.d2}};
  j["encounter"] = {{"miss", {m.encounter.miss.x(), m.encounter.miss.y()}},
                    {"cov_primary", matrix_json(m.encounter.cov_primary)},
                    {"cov_secondary", matrix_json(m.encounter.cov_secondary)},
                    {"hbr", m.encounter.hbr}};
  j["spacing"] = {{"kp", spacing_name(m.spacing_kp)}, {"ks", spacing_name(m.spacing_ks)}};
  j["kp"] = m.kp;
  j["ks"] = m.ks;
  j["layout"] = "rows over ks, each row over kp: pc[i_ks][i_kp]";
  j["pc"] = grid_json(m, m.pc);
  j["log10_pc"] = grid_json(m, m.log10_pc);
  j["g_p"] = grid_json(m, m.g_p);
  j["g_s"] = grid_json(m, m.g_s);
  std::vector<double> sum(m.g_p.size());
  for (size_t i = 0; i < sum.size(); ++i) sum[i] = m.g_p[i] + m.g_s[i];
  j["g_sum"] = grid_json(m, sum);
  nlohmann::json flags = nlohmann::json::array();
  for (size_t r = 0; r < m.ks.size(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (size_t c = 0; c < m.kp.size(); ++c)
      row.push_back(static_cast<int>(m.flags[m.index(r, c)]));
    flags.push_back(std::move(row));
  }
  j["flags"] = std::move(flags);
  j["flag_bits"] = {{"d1p", 1}, {"d1s", 2}, {"d2", 4}};
  j["adaptive_nodes"] = m.adaptive_nodes;
  j["combined"] = max_json(m.combined);
  j["primary"] = max_json(m.primary);
  j["secondary"] = max_json(m.secondary);
  j["factor_range"] = {m.factor_lo, m.factor_hi};
  j["d3"] = {{"mode", m.d3.mode},
             {"code", m.d3.code},
             {"pc_max", number(m.d3.pc_max)},
             {"sf_max", number(m.d3.sf_max)},
             {"pc_one", m.d3.pc_one},
             {"primary", sweep_json(m.d3.primary)},
             {"secondary", sweep_json(m.d3.secondary)}};
  if (m.box) {
    const BoxSummary& b = *m.box;
    auto opt = [](const std::optional<ScaleMaximum>& x) {
      return x ? max_json(*x) : nlohmann::json(nullptr);
    };
    j["box"] = {{"kp", {b.box.kp_lo, b.box.kp_hi}},
                {"ks", {b.box.ks_lo, b.box.ks_hi}},
                {"pc_max", b.max.pc},
                {"at", {b.max.kp, b.max.ks}},
                {"pc_min", b.min.pc},
                {"at_min", {b.min.kp, b.min.ks}},
                {"fraction_d1p", b.fraction_d1p},
                {"fraction_d1s", b.fraction_d1s},
                {"fraction_d2", b.fraction_d2},
                {"combined", opt(b.combined)},
                {"primary", opt(b.primary)},
                {"secondary", opt(b.secondary)}};
  } else {
    j["box"] = nullptr;
  }
  j["d4"] = {{"diluted", m.d4.diluted},
             {"threshold", m.d4.threshold},
             {"sup", m.d4.sup},
             {"basis", m.d4.basis}};
  nlohmann::json r1 = nlohmann::json::array(), r2 = nlohmann::json::array();
  for (const auto& p : m.ridge_ks_of_kp) r1.push_back({p[0], p[1]});
  for (const auto& p : m.ridge_kp_of_ks) r2.push_back({p[0], p[1]});
  j["ridges"] = {{"ks_of_kp", r1}, {"kp_of_ks", r2}};
  return j;
}

}  // namespace apsis::compute
