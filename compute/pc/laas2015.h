// compute/pc/laas2015.h: the positive-term series of Serra et al. (LAAS, 2015) for the 2-D Pc,
// with Orekit's defaults and guaranteed bounds.
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

struct Laas2015Options {
  double abs_accuracy = 1e-30;  // target absolute accuracy of Pc [-] (Orekit's default)
  int max_terms = 37000;        // term cap (Orekit's default, after Serra's thesis) [-]
};

// Serra, Arzelier, Joldes, Lasserre, Rondepierre, Salvy, "Fast and accurate computation of orbital
// collision probability for short-term encounters" (JGCD 39(5), 2016; LAAS report hal-01131384):
// Pc = exp(-p R^2) sum_k c_k, p = 1/(2 sigma_x^2), with c_k > 0 given by a four-term recurrence.
// What Orekit does, and so this:
// - the closed-form bounds l0 = alpha0 (1 - e^(-pR^2)) / p and
//   u0 = min(1, alpha0 (e^(p Omega R^2) - e^(-pR^2)) / (p (1 + Omega))) come first; when
//   u0 - l0 <= abs_accuracy the result is their mean (abs_error = (u0 - l0) / 2, terms = 0, and
//   a warning when the bounds are more than 1 % apart: with the default 1e-30 that is most
//   Pc below ~1e-30, where the mean can be decades off in log10 while within 1e-30);
// - otherwise the number of terms is max(n1, n2) - 1, capped at max_terms, where
//   n1 = 2 ceil(e p R^2 (1 + Omega)) and n2 = ceil(log2(alpha0 e^(p Omega R^2) /
//   (abs_accuracy p sqrt(2 pi n1) (1 + Omega)))).
// lower_bound, upper_bound are l0 and u0 (Serra's guaranteed bounds, as Orekit returns them).
// Where this departs from Orekit's arithmetic (not its algorithm): the recurrence alternates in
// sign and loses up to ~1e11 ulps when p R^2 is large (Alfano's case 5: Orekit's 0.044507 against
// the series' exact 0.0445099), so it runs in double-double arithmetic with power-of-two
// rescaling, which keeps ~1e-13 relative accuracy up to the term cap; the sum stays in log form,
// so far tails keep log10_pc.
// abs_error: the truncation of the series after the last term, estimated from the last terms'
// ratio (geometric tail; capped by Serra's rigorous tail bound c_k <= alpha0 R^2 q^k / (k+1)!,
// q = p R^2 (1 + Omega)), plus the rounding of the log-form assembly. When the cap stops the
// series before abs_accuracy, a warning says so. terms = terms summed.
// Miss (xm, ym) [m] along the principal axes of standard deviations sigma_x, sigma_y [m]; hbr:
// combined hard-body radius [m].
PcResult pc_laas2015_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr,
                               const Laas2015Options& options = {});

// The same on any encounter plane (miss [m], covariance [m^2]), in the principal axes of the
// covariance after CARA's clipping.
PcResult pc_laas2015(const EncounterPlane& plane, double hbr, const Laas2015Options& options = {});

}  // namespace apsis::compute
