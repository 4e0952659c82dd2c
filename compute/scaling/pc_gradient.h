// compute/scaling/pc_gradient.h: the 2-D Pc and its gradient with respect to the encounter-plane
// covariance, in one quadrature pass (what every node of a Kp-Ks map needs).
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// Pc and d(ln Pc)/dA for Pc = P(|x| < R), x ~ N(b, A). With p(x) = N(x; b, A),
//   dPc/dA = 1/2 int_disk p(x) [A^-1 (x-b)(x-b)' A^-1 - A^-1] dx    (spec 2.3, D1),
// so a scale factor K on a part A_k of A = sum K_k^2 A_k gives
//   d ln Pc / d ln K_k = 2 K_k^2 tr(G A_k),  G = d ln Pc / dA.
// The gradient is kept divided by Pc so that it stays finite where Pc underflows.
struct PcGradient {
  double pc = 0;      // probability of collision [-]
  double log_pc = 0;  // ln Pc, finite where pc underflows; -inf for no area [-]
  Matrix2d dlnpc_dcov = Matrix2d::Zero();  // G = d ln Pc / dA, symmetric [1/m^2]
  bool repaired = false;  // A was not positive definite: eigenvalues clipped to (1e-4 R)^2
  bool fast = false;      // the nested Gauss-Chebyshev rules were accepted (else adaptive)
  int nodes = 0;          // integrand evaluations [-]
};

// miss b [m], covariance A [m^2] (symmetric), hbr R [m]. In the principal axes of A the chord
// across the minor axis is integrated in closed form for all three weights (1, z, z^2 - 1 of a
// standard normal: Phi differences, phi differences, z phi differences), the major axis by the
// nested Gauss-Chebyshev rules of pc_foster's fast path (3/7/15/31, then 63/127 nodes; accepted
// when two successive rules agree to 1e-7 on Pc and on every weighted integral), else by globally
// adaptive Gauss-Kronrod in log-scaled form at foster's breakpoints. Relative accuracy ~1e-12 on Pc
// and ~1e-10 absolute on d ln Pc / d ln K. Edge cases: R <= 0 gives Pc 0 (log -inf), R = inf gives
// 1; A == 0 is the hard-body limit (1 inside the disk, 1/2 on its edge, 0 outside, gradient 0); A
// with no positive eigenvalue otherwise, or a non-finite input, gives NaN.
PcGradient pc_gradient(const Vector2d& miss, const Matrix2d& cov, double hbr);

}  // namespace apsis::compute
