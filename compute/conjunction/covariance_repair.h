// compute/conjunction/covariance_repair.h: CARA's remediation of a non-positive-definite 2x2
// encounter-plane covariance by eigenvalue clipping (Hall et al. 2017).
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// CARA's clipping factor: eigenvalues below (kClipFactor * HBR)^2 are raised to it.
inline constexpr double kClipFactor = 1e-4;

struct RepairedCovariance2d {
  Matrix2d cov = Matrix2d::Zero();          // the (possibly clipped) covariance [m^2]
  Vector2d eigenvalues = Vector2d::Zero();  // of the input, ascending [m^2]
  // The eigen-decomposition of `cov` itself: clipped eigenvalues (ascending) and their vectors
  // (columns). Use these rather than decomposing `cov` again: with a clipped eigenvalue 1e18
  // times below the other, a second decomposition loses it to rounding.
  Vector2d eigenvalues_used = Vector2d::Zero();
  Matrix2d eigenvectors = Matrix2d::Identity();
  bool positive_definite = true;  // the input was positive definite
  bool repaired = false;          // at least one eigenvalue was clipped
  bool usable = true;             // false when both eigenvalues were <= 0 (CARA errors out)
};

// Clips the eigenvalues of a symmetric 2x2 covariance [m^2] to at least (kClipFactor * hbr)^2.
// hbr [m] > 0. With hbr == 0 the clip level is 0 and only negative eigenvalues change.
RepairedCovariance2d repair_covariance_2d(const Matrix2d& cov, double hbr);

}  // namespace apsis::compute

namespace apsis::compute {
// The warning every Pc method carries when the clipping changed the covariance. The clip also
// raises positive eigenvalues that are small against the HBR, so it does not say "not positive
// definite" (it did, of a positive definite covariance under a 1e12 m HBR: issue 15, item 7);
// the encounter's own warning says which case it is.
inline constexpr const char* kClippedWarning =
    "encounter-plane covariance eigenvalue below (1e-4 HBR)^2: raised to it as CARA does";
}  // namespace apsis::compute
