#include "compute/propagate/equinoctial.h"

#include <cmath>

namespace apsis::compute {

EquinoctialFrame equinoctial_frame(double chi, double psi, double fr) {
  const double k = 1.0 / (1.0 + chi * chi + psi * psi);
  EquinoctialFrame e;
  e.f = k * Vector3d(1.0 - chi * chi + psi * psi, 2.0 * chi * psi, -2.0 * fr * chi);
  e.g = k * Vector3d(2.0 * fr * chi * psi, (1.0 + chi * chi - psi * psi) * fr, 2.0 * psi);
  return e;
}

std::optional<Equinoctial> equinoctial_from_cartesian(const Vector6d& x, double mu, double fr,
                                                      bool wrap) {
  const Vector3d r = x.head<3>(), v = x.tail<3>();
  const double rmag = r.norm();
  const double v2 = v.squaredNorm();
  const double den = 2 * mu - v2 * rmag;
  if (!(den > 0)) return std::nullopt;  // energy >= 0
  const double a = mu * rmag / den;
  if (!(a > 0) || !std::isfinite(a)) return std::nullopt;
  const double n = std::sqrt(mu / (a * a * a));
  const Vector3d ecc = ((v2 - mu / rmag) * r - r.dot(v) * v) / mu;
  if (!(ecc.squaredNorm() < 1)) return std::nullopt;
  const Vector3d w = r.cross(v).normalized();
  // The set divides by 1 + fr cos i: undefined at its singular inclination.
  if (!(1 + fr * w.z() > 1e-10)) return std::nullopt;
  const double chi = w.x() / (1 + fr * w.z());
  const double psi = -w.y() / (1 + fr * w.z());
  const EquinoctialFrame fg = equinoctial_frame(chi, psi, fr);
  const double af = fg.f.dot(ecc), ag = fg.g.dot(ecc);
  if (!(af * af + ag * ag < 1)) return std::nullopt;
  // Eccentric longitude F from the in-plane coordinates, then Kepler's equation for lambda_M.
  const double X = fg.f.dot(r), Y = fg.g.dot(r);
  const double root = std::sqrt(1 - af * af - ag * ag);
  const double beta = 1 / (1 + root);
  const double sinF = ag + ((1 - ag * ag * beta) * Y - beta * af * ag * X) / (a * root);
  const double cosF = af + ((1 - af * af * beta) * X - beta * af * ag * Y) / (a * root);
  const double F = std::atan2(sinF, cosF);
  double lm = F + ag * cosF - af * sinF;
  if (wrap) {
    lm = std::fmod(lm, 2 * kPi);
    if (lm < 0) lm += 2 * kPi;
  }
  Equinoctial e;
  e << n, af, ag, chi, psi, lm;
  return e;
}

Vector6d cartesian_from_equinoctial(const Equinoctial& e, double mu, double fr) {
  const double n = e(0), af = e(1), ag = e(2), lam = e(5);
  const double a = std::cbrt(mu / (n * n));
  // Kepler's equation in the eccentric longitude: lambda = F + ag cos F - af sin F.
  double big_f = lam, s = std::sin(big_f), c = std::cos(big_f);
  for (int it = 0; it < 50; ++it) {
    const double fx = big_f + ag * c - af * s - lam;
    const double fp = 1.0 - ag * s - af * c;
    const double dx = fx / fp;
    big_f -= dx;
    s = std::sin(big_f);
    c = std::cos(big_f);
    if (std::fabs(dx) < 1e-15 * (1.0 + std::fabs(big_f))) break;
  }
  const double beta = std::sqrt(1.0 - af * af - ag * ag);
  const double b = 1.0 / (1.0 + beta);
  const double X = a * ((1.0 - ag * ag * b) * c + af * ag * b * s - af);
  const double Y = a * ((1.0 - af * af * b) * s + af * ag * b * c - ag);
  const double rn = a * (1.0 - af * c - ag * s);
  const double k = n * a * a / rn;
  const double Xd = k * (af * ag * b * c - (1.0 - ag * ag * b) * s);
  const double Yd = k * ((1.0 - af * af * b) * c - af * ag * b * s);
  const EquinoctialFrame fg = equinoctial_frame(e(3), e(4), fr);
  Vector6d x;
  x << X * fg.f + Y * fg.g, Xd * fg.f + Yd * fg.g;
  return x;
}

}  // namespace apsis::compute
