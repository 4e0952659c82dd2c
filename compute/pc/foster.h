// compute/pc/foster.h: 2-D collision probability by adaptive quadrature (the reference method).
#pragma once
#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// Probability that the relative position falls inside the hard-body disk: the Gaussian of the
// encounter plane integrated in its principal axes. The inner integral (across the disk, along
// the major axis) is a normal probability in closed form; the outer one (along the minor axis,
// x = R sin(theta) to remove the chord's square-root end points) is adaptive Gauss-Kronrod,
// done in log-scaled form so that Pc from 1 down to 1e-300 keeps ~1e-12 relative accuracy.
// A non-positive-definite covariance is clipped as CARA does, with a warning.
// plane: miss [m], covariance [m^2]; hbr: combined hard-body radius [m].
PcResult pc_foster(const EncounterPlane& plane, double hbr);

// The same integral from principal-axis inputs: miss (xm, ym) [m] along axes whose standard
// deviations are sigma_x, sigma_y [m] (no correlation); Orekit's 2-D entry point.
PcResult pc_foster_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr);

}  // namespace apsis::compute
