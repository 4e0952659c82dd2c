// compute/conjunction/encounter.h: encounter-plane geometry of a short-term conjunction.
#pragma once
#include <string>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/core/types.h"

namespace apsis::compute {

// The encounter (conjunction) plane: normal to the relative velocity, through the primary.
// Axes: x = horizontal (z x y), y = the primary's radial direction projected on the plane,
// z = unit relative velocity (secondary minus primary).
struct EncounterPlane {
  Vector2d miss = Vector2d::Zero();  // relative position projected on the plane [m]
  Matrix2d cov = Matrix2d::Zero();   // combined position covariance projected [m^2]
  Eigen::Matrix<double, 2, 3> axes = Eigen::Matrix<double, 2, 3>::Zero();  // rows x, y (inertial)
};

struct Encounter {
  Vector3d r_rel_eci = Vector3d::Zero();  // secondary minus primary [m]
  Vector3d v_rel_eci = Vector3d::Zero();  // [m/s]
  double miss_distance_m = 0;             // |r_rel| at the CDM's TCA [m]
  Vector3d miss_rtn = Vector3d::Zero();   // r_rel in the primary's RTN [m]
  Vector3d v_rel_rtn = Vector3d::Zero();  // v_rel in the primary's RTN [m/s]
  double relative_speed_mps = 0;          // |v_rel| [m/s]
  double crossing_angle_rad = 0;          // angle between the two inertial velocities [rad]
  double tca_offset_s = 0;  // linear correction to TCA, -(r.v)/|v|^2 [s]; ms rounding gives ~1e-4
  double miss_projected_m = 0;  // |plane.miss|: miss at the linearly refined TCA [m]
  Matrix3d cov_combined_eci = Matrix3d::Zero();  // primary + secondary position [m^2]
  EncounterPlane plane;
  // Plane covariance after CARA's eigenvalue clipping (equal to plane.cov when it was PD).
  Matrix2d cov_plane_used = Matrix2d::Zero();
  bool covariance_repaired = false;
  double mahalanobis = 0;  // sqrt(m' C^-1 m) in the plane, with cov_plane_used [-]
  std::vector<std::string> warnings;
};

// Geometry from inertial states and inertial 3x3 position covariances (both objects in one
// frame): position [m], velocity [m/s], covariance [m^2], hbr [m] (for the clipping level).
// Throws InputError when the relative velocity is zero (no encounter plane exists) or both
// plane eigenvalues are <= 0.
Encounter make_encounter(const Vector3d& r1, const Vector3d& v1, const Matrix3d& c1,
                         const Vector3d& r2, const Vector3d& v2, const Matrix3d& c2, double hbr);
Encounter make_encounter(const Conjunction& c);

}  // namespace apsis::compute
