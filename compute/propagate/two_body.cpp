#include "compute/propagate/two_body.h"

#include <cmath>
#include <limits>

namespace apsis::compute {
namespace {

// Stumpff functions c2(psi), c3(psi).
void stumpff(double psi, double& c2, double& c3) {
  if (psi > 1e-6) {
    const double s = std::sqrt(psi);
    c2 = (1.0 - std::cos(s)) / psi;
    c3 = (s - std::sin(s)) / (s * psi);
  } else if (psi < -1e-6) {
    const double s = std::sqrt(-psi);
    c2 = (1.0 - std::cosh(s)) / psi;
    c3 = (std::sinh(s) - s) / (s * -psi);
  } else {
    c2 = 0.5 - psi / 24.0 + psi * psi / 720.0;
    c3 = 1.0 / 6.0 - psi / 120.0 + psi * psi / 5040.0;
  }
}

}  // namespace

double orbital_period(const CartesianState& s, double mu) {
  const double energy = 0.5 * s.v.squaredNorm() - mu / s.r.norm();
  if (energy >= 0) return std::numeric_limits<double>::infinity();
  const double a = -mu / (2.0 * energy);
  return 2.0 * kPi * std::sqrt(a * a * a / mu);
}

CartesianState propagate_two_body(const CartesianState& s0, double dt, double mu) {
  if (dt == 0) return s0;
  const double r0 = s0.r.norm();
  const double v0 = s0.v.norm();
  const double sqmu = std::sqrt(mu);
  const double rv = s0.r.dot(s0.v);
  const double alpha = -v0 * v0 / mu + 2.0 / r0;  // 1/a [1/m]

  // Initial guess of the universal anomaly chi [sqrt(m)].
  double chi;
  if (alpha > 1e-12) {
    chi = sqmu * dt * alpha;
  } else if (alpha < -1e-12) {
    const double a = 1.0 / alpha;
    const double sgn = dt > 0 ? 1.0 : -1.0;
    chi = sgn * std::sqrt(-a) *
          std::log((-2.0 * mu * alpha * dt) / (rv + sgn * std::sqrt(-mu * a) * (1.0 - r0 * alpha)));
  } else {
    const Vector3d h = s0.r.cross(s0.v);
    const double p = h.squaredNorm() / mu;
    const double s = 0.5 * std::atan(1.0 / (3.0 * std::sqrt(mu / (p * p * p)) * dt));
    const double w = std::atan(std::cbrt(std::tan(s)));
    chi = std::sqrt(p) * 2.0 / std::tan(2.0 * w);
  }

  double c2 = 0, c3 = 0, psi = 0, r = r0;
  for (int it = 0; it < 60; ++it) {
    psi = chi * chi * alpha;
    stumpff(psi, c2, c3);
    r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0 * (1.0 - psi * c2);
    const double f =
        sqmu * dt - chi * chi * chi * c3 - rv / sqmu * chi * chi * c2 - r0 * chi * (1.0 - psi * c3);
    const double step = f / r;
    chi += step;
    if (std::fabs(step) < 1e-12 * (1.0 + std::fabs(chi))) break;
  }
  psi = chi * chi * alpha;
  stumpff(psi, c2, c3);
  r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0 * (1.0 - psi * c2);
  const double f = 1.0 - chi * chi / r0 * c2;
  const double g = dt - chi * chi * chi / sqmu * c3;
  const double gdot = 1.0 - chi * chi / r * c2;
  const double fdot = sqmu / (r * r0) * chi * (psi * c3 - 1.0);
  CartesianState out;
  out.r = f * s0.r + g * s0.v;
  out.v = fdot * s0.r + gdot * s0.v;
  return out;
}

}  // namespace apsis::compute
