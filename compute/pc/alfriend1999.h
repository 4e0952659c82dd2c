// compute/pc/alfriend1999.h: Alfriend et al. (1999) closed-form 2-D Pc approximations, as Orekit
// implements them (Alfriend1999, Alfriend1999Max).
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Constant density over the hard-body disk (Alfriend eq. 18): the density at the miss point
// times the disk area, Pc ~ R^2 / (2 sigma_x sigma_y) exp(-dm^2 / 2), with dm the Mahalanobis
// distance of the miss. Good only while R is small against both sigmas; its error is not
// estimated (abs_error stays 0). A value above 1 (R comparable with the sigmas) is capped at 1
// with a warning. Miss (xm, ym) [m] along the principal axes of standard deviations sigma_x,
// sigma_y [m]; hbr: combined hard-body radius [m].
PcResult pc_alfriend1999_principal(double xm, double ym, double sigma_x, double sigma_y,
                                   double hbr);
// The same on any encounter plane (miss [m], covariance [m^2]), in the principal axes of the
// covariance after CARA's clipping.
PcResult pc_alfriend1999(const EncounterPlane& plane, double hbr);

// The maximum of the constant-density Pc over a scaling K of the covariance (Alfriend eq. 21,
// reached at K^2 = dm^2 / 2): Pc_max ~ R^2 / (e dm^2 sigma_x sigma_y). An upper estimate, not a
// probability of this covariance: abs_error stays 0. At a small Mahalanobis distance (zero miss)
// the formula exceeds 1, the true supremum; the value is then capped at 1 with a warning.
PcResult pc_alfriend1999max_principal(double xm, double ym, double sigma_x, double sigma_y,
                                      double hbr);
PcResult pc_alfriend1999max(const EncounterPlane& plane, double hbr);

}  // namespace apsis::compute
