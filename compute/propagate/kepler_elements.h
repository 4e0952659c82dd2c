// compute/propagate/kepler_elements.h: classical orbital elements to a Cartesian state.
#pragma once
#include "compute/core/constants.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {

struct KeplerElements {
  double a = 0;     // semi-major axis [m]
  double e = 0;     // eccentricity [-], < 1
  double i = 0;     // inclination [rad]
  double raan = 0;  // right ascension of the ascending node [rad]
  double argp = 0;  // argument of periapsis [rad]
  double nu = 0;    // true anomaly [rad]
};

// Inertial position [m] and velocity [m/s] of the elements under mu [m^3/s^2].
CartesianState cartesian_from_elements(const KeplerElements& k, double mu = kMuEarth);

}  // namespace apsis::compute
