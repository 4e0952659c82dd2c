// compute/scaling/dilution.h: CARA's operational dilution flag D3 (PcDilution / DilutionMaxPc of
// nasa/CARA_Analysis_Tools, Maximum2DPc; spec 2.3 D3), re-implemented from its documented
// algorithm: a log-grid sweep of the sigma factor Sf with bound expansion and two refinements.
#pragma once
#include <string>
#include <vector>

#include "compute/scaling/scaled_encounter.h"

namespace apsis::compute {

// Which covariances Sf scales (CARA's PriSecScaling): Sf multiplies standard deviations.
enum class DilutionScaling { both, primary, secondary };

struct DilutionOptions {
  double sf_init_lo = 0.5, sf_init_hi = 2.0;               // SfInit, the first sweep's range [-]
  std::vector<double> dlog10_levels{0.02, 0.002, 0.0002};  // dLfLevel: spacing per level [-]
  double red_fact = 1.1;       // RedFact: end points must fall below PcMax / RedFact (> 1) [-]
  double const_tol = 1e-6;     // ConstTol: Pc "constant" at a bound (no point expanding) [-]
  double dilut_tol = 1e-3;     // DilutTol: PcMax/PcOne must differ from 1 by more than this [-]
  double miss_hbr_tol = 1e-8;  // MissDist2HbrTol: |miss - HBR| below this x HBR means equal [-]
  int iter_max = 100;          // itermax
  bool stop_if_robust = true;  // StopCalcIfRobust: not diluted when Pc falls as Sf drops below 1
};

// One PcDilution run.
struct DilutionSweep {
  DilutionScaling scaling = DilutionScaling::both;
  double pc_one = 0;     // Pc at Sf = 1, the nominal 2-D Pc [-]
  bool diluted = false;  // SfMax < 1 and PcMax/PcOne differs from 1 by more than DilutTol
  double pc_max = 0;     // largest Pc of the sweep (capped at 0.5 when the miss exceeds HBR) [-]
  double sf_max = 1;     // its sigma factor [-]
  std::vector<double> sf, pc;  // the sweep's buffers, sorted by Sf, Sf = 1 included [-]
  bool converged = true;
  int iterations = 0;
  bool valid = true;  // false when PcOne is NaN (CARA's NaN outputs)
};

// PcDilution for one scaling. Edge cases as CARA: both covariances zero gives PcOne = 1 or 0 by
// |miss| < HBR, not diluted; the only scaled covariance zero gives no dilution; for 'both' with
// the miss inside the HBR (and stop_if_robust) PcMax = 1 at Sf = 0 (1/2 on the HBR's edge).
// Pc values come from pc_foster (accurate) where CARA uses its 64-point Gauss-Chebyshev PcCircle;
// the robust-region test uses the exact sign of d Pc / d Sf at Sf = 1 where CARA compares Pc at
// Sf^2 = 1 - 4e-8 against PcOne (the same test without its rounding).
DilutionSweep pc_dilution(const ScaledEncounter& enc, DilutionScaling scaling,
                          const DilutionOptions& options = {});

// DilutionMaxPc: code 0 (none), 1 (secondary), 10 (primary), 11 (both, or combined scaling).
// Mode "both" (CARA's default) scales the combined covariance; "separate" runs primary and
// secondary and reports the larger diluted maximum; "primary"/"secondary" one of them.
struct DilutionMaxPc {
  std::string mode = "both";
  int code = 0;                      // 0, 1, 10, 11
  double pc_max = 0;                 // PcMax when diluted, else the nominal Pc (CARA's rule) [-]
  double sf_max = 1;                 // the sigma factor of pc_max (1 when not diluted) [-]
  double pc_one = 0;                 // nominal Pc [-]
  DilutionSweep primary, secondary;  // the runs (both the same run for the one-run modes)
};
// mode: "both", "separate", "primary" or "secondary"; anything else throws InputError.
DilutionMaxPc dilution_max_pc(const ScaledEncounter& enc, const std::string& mode = "both",
                              const DilutionOptions& options = {});

}  // namespace apsis::compute
