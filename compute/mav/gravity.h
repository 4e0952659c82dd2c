// compute/mav/gravity.h: Mars point mass + J2 gravity (spec 4.1), inertial frame with z along
// the spin axis.
#pragma once
#include <cmath>

#include "compute/core/types.h"
#include "compute/mav/constants.h"

namespace apsis::compute {

// Gravitational acceleration [m/s^2] at r [m]:
// a = -mu r / |r|^3 [1 + 1.5 J2 (R/r)^2 (1 - 5 z^2/r^2)] for x, y; [.. (3 - 5 z^2/r^2)] for z.
// j2 = 0 gives the point mass.
inline Vector3d mars_gravity(const Vector3d& r, double j2 = kMarsJ2) {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double k = -kMuMars / (r2 * rn);                       // [1/s^2]
  const double c = 1.5 * j2 * kMarsRadius * kMarsRadius / r2;  // [-]
  const double zz = 5.0 * r.z() * r.z() / r2;                  // [-]
  const double fxy = k * (1.0 + c * (1.0 - zz));
  const double fz = k * (1.0 + c * (3.0 - zz));
  return Vector3d(fxy * r.x(), fxy * r.y(), fz * r.z());
}

// The potential whose gradient mars_gravity is [m^2/s^2] (tests):
// V = mu/r [1 - (J2/2) (R/r)^2 (3 z^2/r^2 - 1)].
inline double mars_potential(const Vector3d& r, double j2 = kMarsJ2) {
  const double rn = r.norm();
  const double s2 = r.z() * r.z() / (rn * rn);
  return kMuMars / rn * (1.0 - 0.5 * j2 * (kMarsRadius / rn) * (kMarsRadius / rn) * (3 * s2 - 1));
}

}  // namespace apsis::compute
