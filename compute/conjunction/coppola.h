// compute/conjunction/coppola.h: Coppola (2012) time bounds of a linear conjunction: the span
// around TCA outside which the chance of entering the hard-body sphere is below gamma.
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// gamma used by CARA's conj_bounds_Coppola.m, Pc3D_Hall and Orekit: about the resolution of a
// double, so a smaller value would not change any Pc that can be represented.
inline constexpr double kCoppolaGamma = 1e-16;
// Orekit's ShortTermEncounter2DDefinition hard-codes alpha_c = 5.864 "for gamma = 1e-16";
// erfcinv(1e-16) is 5.87237, so Orekit's durations are 0.14 % shorter than CARA's. Kept only to
// reproduce Orekit's numbers.
inline constexpr double kOrekitCoppolaAlpha = 5.864;

struct CoppolaBounds {
  double tau0 = 0, tau1 = 0;  // begin and end of the conjunction relative to TCA [s]
  double duration = 0;        // tau1 - tau0 [s]
  double midpoint = 0;        // (tau0 + tau1) / 2 [s]
  // The same bounds for gamma = 1 (no Gaussian margin: only the sphere's own extent) [s].
  double tau0_gamma1 = 0, tau1_gamma1 = 0;
};

// alpha_c = erfcinv(gamma) [-], the half-width factor of Coppola's bounds; gamma in (0, 1].
double coppola_alpha(double gamma);

// Coppola (2012b, AAS 12-248) eqs. 12-16 for the linear relative motion r(t) = r + v t: in the
// frame whose x axis is v, the along-track position conditioned on the cross-track plane has a
// standard deviation sigma_v; tau0 and tau1 widen the sphere's crossing by alpha_c sqrt(2)
// sigma_v each way. r_rel, v_rel: secondary minus primary, inertial [m, m/s]; cov_rel: combined
// position covariance, same frame [m^2]; hbr: combined hard-body radius [m]. A zero relative
// velocity (below 100 machine epsilons) gives -inf/+inf, as CARA does.
CoppolaBounds coppola_bounds(const Vector3d& r_rel, const Vector3d& v_rel, const Matrix3d& cov_rel,
                             double hbr, double gamma = kCoppolaGamma);
// The same from a combined 6x6 position-velocity covariance (only its position block is used:
// the bounds assume no velocity uncertainty) [m^2, m^2/s, m^2/s^2].
CoppolaBounds coppola_bounds(const Vector3d& r_rel, const Vector3d& v_rel, const Matrix6d& cov_rel,
                             double hbr, double gamma = kCoppolaGamma);
// The same with alpha_c given directly (Orekit passes kOrekitCoppolaAlpha) [-].
CoppolaBounds coppola_bounds_alpha(const Vector3d& r_rel, const Vector3d& v_rel,
                                   const Matrix3d& cov_rel, double hbr, double alpha_c);

}  // namespace apsis::compute
