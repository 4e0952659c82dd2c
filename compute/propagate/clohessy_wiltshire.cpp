#include "compute/propagate/clohessy_wiltshire.h"

#include <cmath>

namespace apsis::compute {

Matrix6d cw_stm(double n, double tau) {
  // Clohessy & Wiltshire (1960) / Hill: Vallado, Fundamentals of Astrodynamics, eq. 6-66, with
  // x radial, y along-track, z cross-track.
  const double nt = n * tau;
  const double s = std::sin(nt);
  const double c = std::cos(nt);
  Matrix6d m = Matrix6d::Zero();
  // Positions.
  m(0, 0) = 4 - 3 * c;
  m(0, 3) = s / n;
  m(0, 4) = 2 * (1 - c) / n;
  m(1, 0) = 6 * (s - nt);
  m(1, 1) = 1;
  m(1, 3) = -2 * (1 - c) / n;
  m(1, 4) = (4 * s - 3 * nt) / n;
  m(2, 2) = c;
  m(2, 5) = s / n;
  // Rates.
  m(3, 0) = 3 * n * s;
  m(3, 3) = c;
  m(3, 4) = 2 * s;
  m(4, 0) = -6 * n * (1 - c);
  m(4, 3) = -2 * s;
  m(4, 4) = 4 * c - 3;
  m(5, 2) = -n * s;
  m(5, 5) = c;
  return m;
}

Vector3d cw_displacement(double n, double tau, const Vector3d& dv_rtn) {
  return cw_stm(n, tau).topRightCorner<3, 3>() * dv_rtn;
}

}  // namespace apsis::compute
