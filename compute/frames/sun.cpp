#include "compute/frames/sun.h"

#include <cmath>

#include "compute/core/constants.h"

namespace apsis::compute {

Vector3d sun_direction_eci(const Epoch& utc) {
  const double deg = kPi / 180.0;
  const double n = utc.julian_date() - 2451545.0;    // days from J2000.0
  const double L = (280.460 + 0.9856474 * n) * deg;  // mean longitude
  const double g = (357.528 + 0.9856003 * n) * deg;  // mean anomaly
  const double lambda = L + (1.915 * std::sin(g) + 0.020 * std::sin(2 * g)) * deg;
  const double eps = (23.439 - 0.0000004 * n) * deg;  // obliquity of the ecliptic
  return Vector3d(std::cos(lambda), std::cos(eps) * std::sin(lambda),
                  std::sin(eps) * std::sin(lambda))
      .normalized();
}

}  // namespace apsis::compute
