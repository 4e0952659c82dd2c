// compute/pc/patera2005.h: Patera's (2005) 1-D contour integral for the 2-D Pc, as Orekit
// implements it (three branches, Hipparchus' trapezoid integrator).
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// The trapezoid integrator (Hipparchus' TrapezoidIntegrator as Orekit's Patera2005 uses it):
// stage n has 2^n + 1 nodes (each stage adds the midpoints); from stage min_stages on it stops
// when two stages differ by at most rel_accuracy of their mean or by abs_accuracy.
struct Patera2005Options {
  int min_stages = 5;           // Orekit's default (Hipparchus' own default is 3)
  int max_evaluations = 50000;  // Orekit's default; stage 15 (32769 nodes) is the last that fits
  double rel_accuracy = 1e-6;   // Hipparchus' default
  double abs_accuracy = 1e-15;  // Hipparchus' default, on the integral (not on Pc)
  // apsis' guard against false convergence: a stage is accepted only once its spacing resolves
  // the narrowest feature of the integrand (an a-priori width, see below). Orekit has no such
  // guard and can stop with nothing resolved (Alfano's case 5 gives ~1 there, against 0.0445).
  bool resolve_features = true;
};

// Patera, "Calculating collision probability for arbitrary space vehicle shapes via numerical
// quadrature" (JGCD 28(6), 2005). Stretching x by k = sigma_y / sigma_x makes the Gaussian
// isotropic (sigma = sigma_y) and the disk an ellipse; Pc is then a contour integral over the
// ellipse's parameter theta in [0, 2 pi]:
// - miss > R + 0.1 m (origin outside the disk): Pc = -(1/2pi) int exp(-r^2/2sigma^2) dphi;
// - miss < R - 0.1 m (inside): Pc = 1 - (1/2pi) int exp(-r^2/2sigma^2) dphi;
// - |miss - R| <= 0.1 m: r can vanish, so Orekit integrates (1 - e^-q)/r^2 dphi, q = r^2/2sigma^2,
//   with (1 - e^-q)/q replaced by 1 - q/2 + q^2/6 - q^3/24 + q^4/720 (the last coefficient of
//   the Taylor series is 1/120; Orekit's 1/720 and the truncation make its value on Armellin's
//   row 210 2 % low). This reproduces Orekit's value, integrates the exact (1 - e^-q)/q at the
//   same nodes, reports the difference in abs_error and warns when it matters; when Orekit's
//   series leaves [0, 1] (small sigma) the exact value is returned instead, with a warning.
// phi is the polar angle of the contour point seen from the origin. The normal branches are
// evaluated scaled by exp(-r_min^2/2sigma^2) (r_min the least r on the contour), so far tails
// keep log10_pc. abs_error: the last stage-to-stage difference (Hipparchus' own estimate)
// plus the rounding of the integral's cancellation; a warning when the evaluation budget ends
// before convergence or resolution, and when the last nodes are more than 2 w apart (they may
// miss the feature entirely) abs_error becomes max(pc, 1 - pc). terms = integrand evaluations.
// Feature width (resolve_features): w = min(r_min, sigma^2 / r_min) / (k R) in the normal
// branches (the sweep of phi near the closest contour point, and the Gaussian's fall-off),
// sigma / (k R) in the special one; a stage is accepted once its spacing is at most w / 4.
// Miss (xm, ym) [m] along the principal axes of standard deviations sigma_x, sigma_y [m]; hbr:
// combined hard-body radius [m].
PcResult pc_patera2005_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr,
                                 const Patera2005Options& options = {});

// The same on any encounter plane (miss [m], covariance [m^2]), in the principal axes of the
// covariance after CARA's clipping.
PcResult pc_patera2005(const EncounterPlane& plane, double hbr,
                       const Patera2005Options& options = {});

// Orekit's band around miss = R where the special formula is used [m].
inline constexpr double kPateraEqualityBand = 0.1;

}  // namespace apsis::compute
