// compute/pc/foster.h: 2-D collision probability by adaptive quadrature (the reference method).
#pragma once
#include <span>

#include "compute/conjunction/encounter.h"
#include "compute/core/types.h"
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

// Many encounters at once: out[i] = pc_foster(planes[i], hbr[i]) to rounding (the same rules on
// the same nodes, 1e-13 relative apart at most; tests/compute/pc/foster_batch_test.cpp), each
// step of the rules a loop over all the encounters (exp, erfc, sin and cos four at a time
// through libmvec), so the cost per encounter is that of the rule's nodes alone. Encounters
// neither fixed rule accepts (about 1 in 300 of apsis_bench_pc's) take pc_foster itself.
// planes, hbr and out have the same length.
void pc_foster_batch(std::span<const EncounterPlane> planes, std::span<const double> hbr,
                     std::span<PcResult> out);

// One covariance and HBR, many misses (the manoeuvre trade space): pc_out[i] (and
// log10_pc_out[i] when given: below 1e-308 Pc is 0 and only the log keeps the value) for the
// miss misses[i] [m] with the covariance cov [m^2] and hbr [m]. The covariance's principal axes
// and CARA's clipping are computed once. Accuracy as pc_foster (1e-10 relative, ~1e-13 on the
// oracles' cases; 1e-13 |ln Pc| below the double range); a covariance with no positive
// eigenvalue gives NaN. pc_out (and log10_pc_out) have the length of misses.
void pc_foster_many_misses(const Matrix2d& cov, double hbr, std::span<const Vector2d> misses,
                           std::span<double> pc_out, std::span<double> log10_pc_out = {});

}  // namespace apsis::compute
