#include "compute/pc/hall3d_elements.h"

#include <cmath>

namespace apsis::compute {
namespace {

// A value with its gradient with respect to the six epoch elements (forward-mode AD): the
// Jacobian of the element-to-state map comes out of the same arithmetic as the state, so it
// cannot drift from it the way a hand-derived formula can.
struct Dual {
  double v = 0;
  Vector6d d = Vector6d::Zero();
};
Dual constant(double v) { return Dual{v, Vector6d::Zero()}; }
Dual operator+(const Dual& a, const Dual& b) { return Dual{a.v + b.v, a.d + b.d}; }
Dual operator-(const Dual& a, const Dual& b) { return Dual{a.v - b.v, a.d - b.d}; }
Dual operator-(const Dual& a) { return Dual{-a.v, -a.d}; }
Dual operator*(const Dual& a, const Dual& b) { return Dual{a.v * b.v, a.d * b.v + b.d * a.v}; }
Dual operator*(double s, const Dual& a) { return Dual{s * a.v, s * a.d}; }
Dual operator/(const Dual& a, const Dual& b) {
  const double q = a.v / b.v;
  return Dual{q, (a.d - q * b.d) / b.v};
}
Dual operator/(double s, const Dual& a) { return constant(s) / a; }
Dual operator+(double s, const Dual& a) { return Dual{s + a.v, a.d}; }
Dual operator-(double s, const Dual& a) { return Dual{s - a.v, -a.d}; }
Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return Dual{s, a.d / (2 * s)};
}
Dual sin(const Dual& a) { return Dual{std::sin(a.v), std::cos(a.v) * a.d}; }
Dual cos(const Dual& a) { return Dual{std::cos(a.v), -std::sin(a.v) * a.d}; }
Dual cbrt(const Dual& a) {
  const double c = std::cbrt(a.v);
  return Dual{c, a.d / (3 * c * c)};
}

}  // namespace

std::optional<Equinoctial> equinoctial_from_cartesian(const Vector6d& x, double mu) {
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
  const Vector3d h = r.cross(v);
  const Vector3d w = h.normalized();
  // The prograde set divides by 1 + cos i: undefined for an exactly retrograde orbit.
  if (!(w.z() + 1 > 1e-10)) return std::nullopt;
  const double chi = w.x() / (1 + w.z());
  const double psi = -w.y() / (1 + w.z());
  const double c = 1 + chi * chi + psi * psi;
  const Vector3d f(1 - chi * chi + psi * psi, 2 * chi * psi, -2 * chi);
  const Vector3d g(2 * chi * psi, 1 + chi * chi - psi * psi, 2 * psi);
  const Vector3d fhat = f / c, ghat = g / c;
  const double af = fhat.dot(ecc), ag = ghat.dot(ecc);
  if (!(af * af + ag * ag < 1)) return std::nullopt;
  // Eccentric longitude F from the in-plane coordinates, then Kepler's equation for lambda_M.
  const double X = fhat.dot(r), Y = ghat.dot(r);
  const double root = std::sqrt(1 - af * af - ag * ag);
  const double beta = 1 / (1 + root);
  const double sinF = ag + ((1 - ag * ag * beta) * Y - beta * af * ag * X) / (a * root);
  const double cosF = af + ((1 - af * af * beta) * X - beta * af * ag * Y) / (a * root);
  const double F = std::atan2(sinF, cosF);
  double lm = std::fmod(F + ag * cosF - af * sinF, 2 * kPi);
  if (lm < 0) lm += 2 * kPi;
  Equinoctial e;
  e << n, af, ag, chi, psi, lm;
  return e;
}

PropagatedState propagate_equinoctial(const Equinoctial& e0, double dt, double mu) {
  Dual el[6];
  for (int k = 0; k < 6; ++k) {
    el[k].v = e0(k);
    el[k].d(k) = 1;
  }
  const Dual& n = el[0];
  const Dual& af = el[1];
  const Dual& ag = el[2];
  const Dual& chi = el[3];
  const Dual& psi = el[4];
  const Dual lambda = el[5] + dt * n;

  // Kepler's equation lambda = F + ag cos F - af sin F, solved in double by Newton's method;
  // one Newton step in dual arithmetic then carries the implicit derivative dF/dE exactly.
  double F = lambda.v;
  for (int it = 0; it < 50; ++it) {
    const double res = F + ag.v * std::cos(F) - af.v * std::sin(F) - lambda.v;
    const double der = 1 - ag.v * std::sin(F) - af.v * std::cos(F);
    const double step = res / der;
    F -= step;
    if (std::fabs(step) < 1e-15) break;
  }
  const double sF = std::sin(F), cF = std::cos(F);
  const Dual kepler = constant(F) + ag * constant(cF) - af * constant(sF);
  const Dual fd = constant(F) + (lambda - kepler) / constant(1 - ag.v * sF - af.v * cF);
  const Dual sinF = sin(fd), cosF = cos(fd);

  const Dual a = cbrt(mu / (n * n));
  const Dual root = sqrt(1.0 - af * af - ag * ag);
  const Dual beta = 1.0 / (1.0 + root);
  const Dual X = a * ((1.0 - beta * ag * ag) * cosF + beta * af * ag * sinF - af);
  const Dual Y = a * ((1.0 - beta * af * af) * sinF + beta * af * ag * cosF - ag);
  const Dual rr = a * (1.0 - af * cosF - ag * sinF);
  const Dual vs = n * a * a / rr;
  const Dual Xd = vs * (beta * af * ag * cosF - (1.0 - beta * ag * ag) * sinF);
  const Dual Yd = vs * ((1.0 - beta * af * af) * cosF - beta * af * ag * sinF);

  const Dual c = 1.0 + chi * chi + psi * psi;
  const Dual f[3] = {(1.0 - chi * chi + psi * psi) / c, 2.0 * chi * psi / c, -2.0 * chi / c};
  const Dual g[3] = {2.0 * chi * psi / c, (1.0 + chi * chi - psi * psi) / c, 2.0 * psi / c};

  PropagatedState out;
  for (int k = 0; k < 3; ++k) {
    const Dual rk = X * f[k] + Y * g[k];
    const Dual vk = Xd * f[k] + Yd * g[k];
    out.x(k) = rk.v;
    out.x(k + 3) = vk.v;
    out.jac.row(k) = rk.d.transpose();
    out.jac.row(k + 3) = vk.d.transpose();
  }
  return out;
}

}  // namespace apsis::compute
