// compute/pc/chan1997.h: Chan's (1997) series for the 2-D Pc, with Orekit's term-count rule.
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Chan's zeroth-order series (Chan 1997; Chan 2008, ch. 5): the Gaussian and the disk are mapped
// to an isotropic problem of equal area, which gives Pc as a Poisson-weighted sum
//   Pc = sum_{k<M} e^(-v/2) (v/2)^k / k! * P(k+1, u/2),
// u = R^2 / (sigma_x sigma_y), v = xm^2/sigma_x^2 + ym^2/sigma_y^2, P the regularized lower
// incomplete gamma function (1 - e^(-u/2) sum_{j<=k} (u/2)^j / j!, computed without that
// cancellation). M follows Orekit (after Chan's recommendation): 3 terms if u <= 0.01 or v <= 1,
// else 10 if u <= 1 or v <= 9, else 20 if u <= 25 or v <= 25, else 60.
// The equal-area mapping is an approximation (0.1 % to several orders of magnitude off for very
// elongated covariances, e.g. 1.7e-202 against 0.045 on Alfano's case 5), and the method gives
// no estimate of it: abs_error stays 0. terms = M. The sum is done in log form, so far-tail
// results keep log10_pc. Miss (xm, ym) [m] along the principal axes of standard deviations
// sigma_x, sigma_y [m]; hbr: combined hard-body radius [m].
PcResult pc_chan1997_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr);

// The same on any encounter plane (miss [m], covariance [m^2]), in the principal axes of the
// covariance after CARA's clipping.
PcResult pc_chan1997(const EncounterPlane& plane, double hbr);

// Orekit's term count for u = R^2/(sigma_x sigma_y) and v (squared Mahalanobis distance) [-].
int chan1997_terms(double u, double v);

}  // namespace apsis::compute
