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
