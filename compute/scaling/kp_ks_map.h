// compute/scaling/kp_ks_map.h: the scaled-Pc map over (Kp, Ks) with the dilution flags D1p, D1s,
// D2 at every node, the one-factor maxima, CARA's D3, the threshold flag D4 and the summary over a
// realistic box (spec 2.3, 2.4). Contours (Pc = T, g_p + g_s = 0) are the report layer's: the
// grids they need are kept here.
#pragma once
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compute/scaling/dilution.h"
#include "compute/scaling/scaled_encounter.h"

namespace apsis::compute {

enum class AxisSpacing { log, linear };

// One grid axis of sigma scale factors [-]: n nodes from lo to hi inclusive.
struct ScaleAxis {
  double lo = 0.1, hi = 10;  // [-]; lo > 0 for log spacing, lo >= 0 for linear
  int n = 81;                // 2..512
  AxisSpacing spacing = AxisSpacing::log;
};

// The realistic box B = [kp_lo, kp_hi] x [ks_lo, ks_hi] of sigma factors (spec 3) [-].
struct RealisticBox {
  double kp_lo = 0.5, kp_hi = 2, ks_lo = 0.5, ks_hi = 2;
};

struct KpKsMapOptions {
  ScaleAxis kp, ks;
  std::optional<RealisticBox> box;
  double threshold = 1e-4;  // action threshold T for D4 (CARA red, spec 6.1) [-]
  // Range of the one-factor maximisations (combined, primary-only, secondary-only) [-].
  double factor_lo = 1e-3, factor_hi = 1e3;
  std::string d3_mode = "both";  // CARA's PriSecScaling for D3 ("both" is CARA's default)
  DilutionOptions d3;
  bool ridges = true;  // compute the ridge polylines (one 1-D maximisation per grid line)
  int box_cells = 64;  // midpoint cells per side of the box's flag fractions (4..1024)
};

// A point of the (Kp, Ks) plane with its Pc.
struct KpKsPoint {
  double kp = 1, ks = 1;  // [-]
  double pc = 0;          // [-]
};

struct BoxSummary {
  RealisticBox box;
  KpKsPoint max, min;  // max and min of Pc over B, refined beyond the grid [-]
  // Fractions of B's area (measured in the map's spacing: log K for log axes) where the flags
  // hold, by the midpoint rule on box_cells x box_cells cells [-].
  double fraction_d1p = 0, fraction_d1s = 0, fraction_d2 = 0;
  // Maxima along the diagonal Kp = Ks and the axes Ks = 1 (primary), Kp = 1 (secondary) within B;
  // absent when the line misses B.
  std::optional<ScaleMaximum> combined, primary, secondary;
};

// D4 (spec 2.3): nominal Pc below T while the sup over B (or over the combined sweep when no box
// is given) reaches T.
struct ThresholdDilution {
  bool diluted = false;
  double threshold = 1e-4;  // [-]
  double sup = 0;           // the supremum compared with T [-]
  std::string basis;        // "box" or "combined sweep"
};

struct KpKsMap {
  ScaledEncounter encounter;
  std::vector<double> kp, ks;  // grid axes [-]
  AxisSpacing spacing_kp = AxisSpacing::log, spacing_ks = AxisSpacing::log;
  // Node values, row-major with ROWS OVER KS and COLUMNS OVER KP: index i_ks * kp.size() + i_kp.
  std::vector<double> pc;        // [-]
  std::vector<double> log10_pc;  // finite where pc underflows (-inf for no area) [-]
  std::vector<double> g_p, g_s;  // d ln Pc / d ln Kp, d ln Pc / d ln Ks [-]
  std::vector<uint8_t> flags;    // bit 0 D1p (g_p < 0), bit 1 D1s (g_s < 0), bit 2 D2 (sum < 0)
  int adaptive_nodes = 0;        // nodes the fast quadrature refused (adaptive path) [-]

  ScaledPcPoint nominal;  // (1, 1): pc, g_p, g_s, d1p, d1s, d2
  double threshold = 1e-4;
  double factor_lo = 1e-3, factor_hi = 1e3;   // range of the one-factor maxima [-]
  ScaleMaximum combined, primary, secondary;  // one-factor maxima over [factor_lo, factor_hi]
  DilutionMaxPc d3;
  std::optional<BoxSummary> box;
  ThresholdDilution d4;
  // Ridges: Ks*(Kp) = argmax_Ks Pc(Kp, .) for every grid Kp, and Kp*(Ks) likewise, as (kp, ks)
  // polylines within the grid's range (for drawing; the D1 boundaries).
  std::vector<std::array<double, 2>> ridge_ks_of_kp, ridge_kp_of_ks;

  size_t index(size_t i_ks, size_t i_kp) const { return i_ks * kp.size() + i_kp; }
  double pc_at(size_t i_ks, size_t i_kp) const { return pc[index(i_ks, i_kp)]; }
  double g_sum_at(size_t i_ks, size_t i_kp) const {
    return g_p[index(i_ks, i_kp)] + g_s[index(i_ks, i_kp)];
  }
};

// The grid of n sigma factors of an axis [-]. Throws InputError for n outside 2..512, lo >= hi,
// lo <= 0 on a log axis, lo < 0 on a linear one, or a non-finite bound.
std::vector<double> scale_axis_values(const ScaleAxis& axis);

// Only the node values (pc, log10_pc, g_p, g_s, flags) on the grid: the map's inner loop.
void fill_kp_ks_grid(const ScaledEncounter& enc, KpKsMap& map);

// The whole map. Throws InputError for bad options (axes, a box with lo > hi or a bound <= 0, a
// threshold outside (0, 1], a factor range 0 < lo < hi, box_cells outside 4..1024).
KpKsMap kp_ks_map(const ScaledEncounter& enc, const KpKsMapOptions& options = {});

// The box summary alone (used by the map; exposed for the manoeuvre trade space, spec 5.4).
BoxSummary summarize_box(const ScaledEncounter& enc, const RealisticBox& box,
                         AxisSpacing spacing = AxisSpacing::log, int cells = 64);

// JSON form: see the field list in kp_ks_map.cpp (to_json). Grids are arrays of rows over ks,
// each row over kp; an underflowed log10 Pc is null.
nlohmann::json to_json(const KpKsMap& map);

}  // namespace apsis::compute
