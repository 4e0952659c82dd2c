#include "compute/frames/earth_rotation.h"

#include <cmath>

#include "compute/core/constants.h"

namespace apsis::compute {

double gmst_rad(const Epoch& utc) {
  // IAU 1982 GMST polynomial in Julian centuries of UT1 from J2000 (Vallado eq. 3-47) [s].
  const double t = (utc.julian_date() - 2451545.0) / 36525.0;
  double s = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t -
             6.2e-6 * t * t * t;
  s = std::fmod(s, 86400.0);
  if (s < 0) s += 86400.0;
  return s / 86400.0 * 2.0 * kPi;
}

void itrf_to_inertial(const Epoch& utc, const Vector3d& r, const Vector3d& v, Vector3d& r_eci,
                      Vector3d& v_eci) {
  const double th = gmst_rad(utc);
  const Eigen::AngleAxisd rot(th, Vector3d::UnitZ());  // Earth-fixed -> inertial
  const Vector3d omega(0, 0, kEarthRotationRate);
  r_eci = rot * r;
  v_eci = rot * (v + omega.cross(r));
}

}  // namespace apsis::compute
