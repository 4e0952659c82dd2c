#include "compute/propagate/kepler_elements.h"

#include <cmath>

namespace apsis::compute {

CartesianState cartesian_from_elements(const KeplerElements& k, double mu) {
  const double p = k.a * (1.0 - k.e * k.e);  // semi-latus rectum [m]
  const double r = p / (1.0 + k.e * std::cos(k.nu));
  // Perifocal frame.
  const Vector3d r_pqw(r * std::cos(k.nu), r * std::sin(k.nu), 0.0);
  const double s = std::sqrt(mu / p);
  const Vector3d v_pqw(-s * std::sin(k.nu), s * (k.e + std::cos(k.nu)), 0.0);
  const Matrix3d rot =
      (Eigen::AngleAxisd(k.raan, Vector3d::UnitZ()) * Eigen::AngleAxisd(k.i, Vector3d::UnitX()) *
       Eigen::AngleAxisd(k.argp, Vector3d::UnitZ()))
          .toRotationMatrix();
  return {rot * r_pqw, rot * v_pqw};
}

}  // namespace apsis::compute
