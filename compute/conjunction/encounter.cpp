#include "compute/conjunction/encounter.h"

#include <cmath>
#include <cstdio>

#include "compute/conjunction/covariance_repair.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"

namespace apsis::compute {

Encounter make_encounter(const Vector3d& r1, const Vector3d& v1, const Matrix3d& c1,
                         const Vector3d& r2, const Vector3d& v2, const Matrix3d& c2, double hbr) {
  Encounter e;
  e.r_rel_eci = r2 - r1;
  e.v_rel_eci = v2 - v1;
  e.miss_distance_m = e.r_rel_eci.norm();
  const Matrix3d rtn = rtn_to_inertial(r1, v1);
  e.miss_rtn = rtn.transpose() * e.r_rel_eci;
  e.v_rel_rtn = rtn.transpose() * e.v_rel_eci;
  e.relative_speed_mps = e.v_rel_eci.norm();
  e.crossing_angle_rad = std::atan2(v1.cross(v2).norm(), v1.dot(v2));
  e.cov_combined_eci = c1 + c2;
  e.cov_combined_eci = 0.5 * (e.cov_combined_eci + e.cov_combined_eci.transpose()).eval();

  // A relative speed below a micrometre per second leaves no encounter plane [m/s].
  if (!(e.relative_speed_mps > 1e-6)) {
    throw InputError("", 0, "X_DOT",
                     "the relative velocity is zero: no encounter plane exists (identical "
                     "orbits?)");
  }
  const Vector3d z = e.v_rel_eci / e.relative_speed_mps;
  e.tca_offset_s = -e.r_rel_eci.dot(e.v_rel_eci) / (e.relative_speed_mps * e.relative_speed_mps);
  // y: the primary's radial direction, projected on the plane; if radial is along z, fall back
  // to the primary's normal direction.
  Vector3d y = rtn.col(0) - rtn.col(0).dot(z) * z;
  if (y.norm() < 1e-8) y = rtn.col(2) - rtn.col(2).dot(z) * z;
  y.normalize();
  const Vector3d x = y.cross(z);
  e.plane.axes.row(0) = x.transpose();
  e.plane.axes.row(1) = y.transpose();
  e.plane.miss = e.plane.axes * e.r_rel_eci;
  e.plane.cov = e.plane.axes * e.cov_combined_eci * e.plane.axes.transpose();
  e.plane.cov = 0.5 * (e.plane.cov + e.plane.cov.transpose()).eval();
  e.miss_projected_m = e.plane.miss.norm();

  const RepairedCovariance2d rep = repair_covariance_2d(e.plane.cov, hbr);
  if (!rep.usable) {
    throw InputError("", 0, "CR_R",
                     "the combined covariance projected on the encounter plane has no positive "
                     "eigenvalue: it cannot be repaired");
  }
  e.cov_plane_used = rep.cov;
  e.covariance_repaired = rep.repaired;
  if (rep.repaired) {
    const double floor_m2 = (kClipFactor * hbr) * (kClipFactor * hbr);
    char buf[320];
    if (rep.positive_definite) {
      std::snprintf(buf, sizeof buf,
                    "encounter-plane covariance eigenvalue below (1e-4 HBR)^2 = %.4g m^2 "
                    "(eigenvalues %.4g, %.4g m^2, HBR %.4g m: the HBR is large against the "
                    "covariance); raised to it as CARA does",
                    floor_m2, rep.eigenvalues(0), rep.eigenvalues(1), hbr);
    } else {
      std::snprintf(buf, sizeof buf,
                    "encounter-plane covariance not positive definite (eigenvalues %.4g, %.4g "
                    "m^2); clipped to (1e-4 HBR)^2 = %.4g m^2 as CARA does",
                    rep.eigenvalues(0), rep.eigenvalues(1), floor_m2);
    }
    e.warnings.push_back(buf);
  }
  e.mahalanobis = std::sqrt(e.plane.miss.dot(rep.cov.ldlt().solve(e.plane.miss)));
  return e;
}

Encounter make_encounter(const Conjunction& c) {
  return make_encounter(c.primary.r_eci, c.primary.v_eci, c.primary.cov_eci.topLeftCorner<3, 3>(),
                        c.secondary.r_eci, c.secondary.v_eci,
                        c.secondary.cov_eci.topLeftCorner<3, 3>(), c.hbr_m);
}

}  // namespace apsis::compute
