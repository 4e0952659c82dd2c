// compute/scaling/scaled_encounter.h: the encounter plane with the two objects' covariances kept
// apart, so that each can be scaled: Pc(Kp, Ks) = Pc(b, Kp^2 Ap + Ks^2 As, R) (spec 2.1).
// K scales standard deviations: a covariance is multiplied by K^2.
#pragma once
#include <limits>

#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/types.h"
#include "compute/pc/pc_result.h"
#include "compute/scaling/pc_gradient.h"

namespace apsis::compute {

struct ScaledEncounter {
  Vector2d miss = Vector2d::Zero();           // b, relative position on the plane [m]
  Matrix2d cov_primary = Matrix2d::Zero();    // Ap = P Cp P' [m^2]
  Matrix2d cov_secondary = Matrix2d::Zero();  // As = P Cs P' [m^2]
  double hbr = 0;                             // combined hard-body radius R [m]
  Eigen::Matrix<double, 2, 3> axes =
      Eigen::Matrix<double, 2, 3>::Zero();  // P: rows x, y (inertial)
  // The inertial 3x3 position covariances were exactly zero (CARA's edge cases of D3).
  bool primary_cov_zero = false, secondary_cov_zero = false;
};

// From inertial states and 3x3 position covariances at TCA (position [m], velocity [m/s],
// covariance [m^2], hbr [m]): the plane axes and miss are make_encounter's (same frame and
// projection, so scaled_pc(enc, 1, 1) is pc_foster of make_encounter(...).plane); each covariance
// is projected with those axes. Throws InputError for a zero relative velocity or a bad HBR.
// Unlike make_encounter, zero covariances are accepted (the hard-body limit).
ScaledEncounter make_scaled_encounter(const Vector3d& r1, const Vector3d& v1, const Matrix3d& c1,
                                      const Vector3d& r2, const Vector3d& v2, const Matrix3d& c2,
                                      double hbr);
ScaledEncounter make_scaled_encounter(const Conjunction& c);

// An encounter given on the plane directly: miss [m], Ap, As [m^2], hbr [m]. Throws InputError
// for a non-finite input, an asymmetric or negative-diagonal covariance, or hbr < 0.
ScaledEncounter make_scaled_encounter(const Vector2d& miss, const Matrix2d& cov_primary,
                                      const Matrix2d& cov_secondary, double hbr);

// Kp^2 Ap + Ks^2 As [m^2]; kp, ks are sigma scale factors [-].
Matrix2d scaled_covariance(const ScaledEncounter& enc, double kp, double ks);
EncounterPlane scaled_plane(const ScaledEncounter& enc, double kp, double ks);

// Pc(b, Kp^2 Ap + Ks^2 As, R) by pc_foster (the reference method) [-]. kp, ks >= 0 [-].
PcResult scaled_pc(const ScaledEncounter& enc, double kp, double ks);

// Pc and its log-derivatives at one (Kp, Ks), from one quadrature pass (pc_gradient).
struct ScaledPcPoint {
  double kp = 1, ks = 1;            // sigma scale factors [-]
  double pc = 0;                    // [-]
  double log10_pc = 0;              // finite where pc underflows [-]
  double g_p = 0, g_s = 0;          // d ln Pc / d ln Kp, d ln Pc / d ln Ks [-]
  double dpc_dkp = 0, dpc_dks = 0;  // dPc/dKp, dPc/dKs [-]
  bool d1p = false;                 // primary-diluted: g_p < 0 (spec 2.3 D1)
  bool d1s = false;                 // secondary-diluted: g_s < 0
  bool d2 = false;        // combined-diluted: g_p + g_s < 0 (D2, a directional derivative)
  bool repaired = false;  // the scaled covariance was clipped
};
ScaledPcPoint scaled_pc_point(const ScaledEncounter& enc, double kp, double ks);

// Maximum of Pc(b, K^2 A_scaled + A_fixed, R) over K in [k_lo, k_hi] (K a sigma factor): a scan
// of ln Pc on a log grid (at most 0.05 decade apart, at least `scan_points`), then the root of
// d ln Pc / d ln K (exact, from pc_gradient) bracketed around the best node, by safeguarded
// secant to |d ln K| < 1e-10; Brent (Boost.Math) on ln Pc where the derivative does not bracket.
// combined scaling: A_scaled = Ap + As, A_fixed = 0; primary only: Ap, As; secondary: As, Ap.
struct ScaleMaximum {
  double k_star = 1;                                               // argmax [-]
  double pc_max = 0;                                               // [-]
  double log10_pc_max = -std::numeric_limits<double>::infinity();  // [-]
  bool at_bound = false;  // the maximum is at k_lo or k_hi (Pc still rising outward)
  int evaluations = 0;
};
ScaleMaximum maximize_over_scale(const Vector2d& miss, const Matrix2d& a_scaled,
                                 const Matrix2d& a_fixed, double hbr, double k_lo, double k_hi,
                                 int scan_points = 41);
// The same search for the minimum (used for the realistic box's minimum).
ScaleMaximum minimize_over_scale(const Vector2d& miss, const Matrix2d& a_scaled,
                                 const Matrix2d& a_fixed, double hbr, double k_lo, double k_hi,
                                 int scan_points = 41);

// The three one-factor scalings of spec 2.1 over [k_lo, k_hi]: combined Pc(K, K), primary-only
// Pc(K, 1), secondary-only Pc(1, K).
ScaleMaximum max_combined(const ScaledEncounter& enc, double k_lo, double k_hi);
ScaleMaximum max_primary(const ScaledEncounter& enc, double k_lo, double k_hi);
ScaleMaximum max_secondary(const ScaledEncounter& enc, double k_lo, double k_hi);

}  // namespace apsis::compute
