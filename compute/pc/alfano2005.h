// compute/pc/alfano2005.h: Alfano's (2005) Simpson-type series for the 2-D Pc, with Orekit's
// term-count rule.
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Alfano (2005), "A numerical implementation of spherical object collision probability": the
// disk is cut into strips across the minor axis x; each strip's probability is the chord's normal
// probability along y times the density in x (folded on x -> -x), and the strips are summed by
// Simpson's rule over [-R, 0] with 2M steps of R/(2M), the first node moved in by 0.015 step
// (the chord is zero at x = -R) and weighted 2 as Alfano prescribes. The order follows Orekit:
//   M = int(5 R / min(sigma_x, sigma_y, |miss|)), clamped to [10, 100000]
// (zero miss gives 100000; a ratio within rounding of an integer takes that integer). Simpson on
// the chord's square-root end points converges slowly (about 5e-6 relative at M = 10 on Orekit's
// cases); the method gives no estimate of its error, so abs_error stays 0 (compare with
// pc_foster). Each chord's probability is a normal interval computed without cancellation
// (compute/stats/normal.h), not Alfano's difference of two erf values: that difference loses all
// digits once both chord ends are in the same tail. Orekit's -5 % on its "CDM 2" case
// (2.1652e-20 against this series' 2.27959e-20 at the same M = 10) is that rounding, not the
// series.
// terms = M (2M + 1 strip evaluations). Strips are summed in log form, so far-tail results
// keep log10_pc. Miss (xm, ym) [m] along the principal axes of standard deviations sigma_x,
// sigma_y [m]; hbr: combined hard-body radius [m].
PcResult pc_alfano2005_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr);

// The same on any encounter plane (miss [m], covariance [m^2]), in the principal axes of the
// covariance after CARA's clipping.
PcResult pc_alfano2005(const EncounterPlane& plane, double hbr);

// Orekit's order M for the inputs above [-].
int alfano2005_terms(double xm, double ym, double sigma_x, double sigma_y, double hbr);

}  // namespace apsis::compute
