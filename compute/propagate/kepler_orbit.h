// compute/propagate/kepler_orbit.h: fast Kepler motion of one state for Monte Carlo trials:
// f and g functions in the eccentric-anomaly difference, solved by Newton or Halley steps from
// a close guess with the sine and cosine carried along (no trig call per step).
//
// propagate_two_body (two_body.h) is the general routine (universal variables, any orbit); this
// one is its fast path for bound orbits when the caller has a good starting anomaly, as the
// search nodes of mc_twobody do (compute/pc/monte_carlo.h), and falls back to it otherwise.
#pragma once
#include <cmath>
#include <limits>

#include "compute/core/constants.h"
#include "compute/core/types.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {

// sin and cos of a small angle by Taylor series (|d| <= 0.05: the first omitted terms are below
// 1e-21): the Newton steps of a trial start from the nominal orbit's anomaly, whose sine and
// cosine are stored per node, so a trial's position at a node costs no trig call.
inline void small_sincos(double d, double& s, double& c) {
  // Horner form with the inverse factors as constants: a division costs as much as ten
  // multiplications, and the compiler may not turn d / 6 into d * (1/6) itself.
  constexpr double k6 = 1.0 / 6, k20 = 1.0 / 20, k42 = 1.0 / 42, k72 = 1.0 / 72;
  constexpr double k2 = 0.5, k12 = 1.0 / 12, k30 = 1.0 / 30, k56 = 1.0 / 56, k90 = 1.0 / 90;
  const double d2 = d * d;
  s = d * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42 * (1.0 - d2 * k72))));
  c = 1.0 - d2 * k2 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56 * (1.0 - d2 * k90))));
}

// An anomaly with its sine and cosine [rad, -, -].
struct Anomaly {
  double x = 0, s = 0, c = 1;
};

// Kepler motion from a state at t = 0. Elliptic orbits use f and g in the eccentric-anomaly
// difference x = E(t) - E(0), for which Kepler's equation reads
//   n t = x + (sigma0 / sqrt(a)) (1 - cos x) - (1 - r0 / a) sin x,  sigma0 = r0.v0 / sqrt(mu)
// (Battin 1999, sec. 4.4; no singularity at e = 0, so GEO and leader-follower orbits are fine).
// Unbound orbits fall back to universal variables (propagate_two_body).
struct KeplerOrbit {
  Vector3d r0, v0;
  double r0n = 0, a = 0, n = 0, inv_n = 0, a_over_r0 = 0, coef_a = 0, coef_b = 0;
  double sqrt_mu_a_over_r0 = 0;
  bool elliptic = false;
  bool moderate = false;  // e < 0.9: a single Halley step from a close guess is enough

  KeplerOrbit() = default;
  KeplerOrbit(const Vector3d& r, const Vector3d& v) : r0(r), v0(v) {
    r0n = r.norm();
    const double alpha = 2.0 / r0n - v.squaredNorm() / kMuEarth;  // 1/a [1/m]
    elliptic = alpha * r0n > 1e-9;
    if (elliptic) {
      a = 1.0 / alpha;
      n = std::sqrt(kMuEarth * alpha * alpha * alpha);
      inv_n = 1.0 / n;
      a_over_r0 = a / r0n;
      coef_a = r.dot(v) / std::sqrt(kMuEarth * a);  // e sin E0
      coef_b = 1.0 - r0n / a;                       // e cos E0
      sqrt_mu_a_over_r0 = std::sqrt(kMuEarth * a) / r0n;
      moderate = coef_a * coef_a + coef_b * coef_b < 0.81;
    }
  }

  double period() const {
    return elliptic ? 2.0 * kPi / n : std::numeric_limits<double>::infinity();
  }
  // Perigee radius [m]; for an unbound orbit half the radius at t = 0 (a floor for bounds).
  double perigee() const {
    return elliptic ? a * (1.0 - std::sqrt(coef_a * coef_a + coef_b * coef_b)) : 0.5 * r0n;
  }

  // Position and velocity at t [s]; k is the guess of the anomaly difference (with its sine
  // and cosine) on entry and the solution on exit; rn = |r| [m].
  [[gnu::always_inline]] inline void at(double t, Anomaly& k, Vector3d& r, Vector3d& v,
                                        double& rn) const {
    if (!elliptic || !solve(t, k)) {
      at_universal(t, r, v, rn);
      return;
    }
    state(t, k, r, v, rn);
  }

  // One Newton (halley = false) or Halley step on Kepler's equation from k; dx is the step
  // [rad].
  [[gnu::always_inline]] inline void step(double t, Anomaly& k, double& dx,
                                          bool halley = false) const {
    const double f = k.x + coef_a * (1.0 - k.c) - coef_b * k.s - n * t;
    const double fp = 1.0 + coef_a * k.s - coef_b * k.c;  // r / a > 0
    if (halley) {
      const double fpp = coef_a * k.c + coef_b * k.s;
      dx = f * fp / (fp * fp - 0.5 * f * fpp);
    } else {
      dx = f / fp;
    }
    k.x -= dx;
    if (std::fabs(dx) <= 0.05) {
      // Rotate sin and cos by -dx: exact to rounding, no trig call.
      double sd, cd;
      small_sincos(dx, sd, cd);
      const double s1 = k.s * cd - k.c * sd, c1 = k.c * cd + k.s * sd;
      k.s = s1;
      k.c = c1;
    } else {
      k.s = std::sin(k.x);
      k.c = std::cos(k.x);
    }
  }

  // Newton from k until it settles; false if it does not (never seen for e < 0.99).
  // Quadratic convergence: after a step dx the error is at most ~e/(1-e) dx^2, so a step below
  // 1e-7 rad ends it (error < 1e-13 rad: micrometres even in GEO) without one more evaluation.
  bool solve(double t, Anomaly& k) const {
    for (int it = 0; it < 40; ++it) {
      double dx;
      step(t, k, dx);
      if (std::fabs(dx) < 1e-7) return true;
    }
    return false;
  }

  // Position and velocity from the solved anomaly (f and g functions).
  [[gnu::always_inline]] inline void state(double t, const Anomaly& k, Vector3d& r, Vector3d& v,
                                           double& rn) const {
    const double s = k.s, c = k.c, omc = 1.0 - c;
    rn = a * (1.0 + coef_a * s - coef_b * c);
    const double inv_rn = 1.0 / rn;
    const double f = 1.0 - a_over_r0 * omc;
    const double g = t - (k.x - s) * inv_n;
    const double fd = -sqrt_mu_a_over_r0 * s * inv_rn;
    const double gd = 1.0 - a * omc * inv_rn;
    r = f * r0 + g * v0;
    v = fd * r0 + gd * v0;
  }

  // The unbound (or unsolved) case: universal variables (propagate_two_body), out of line to
  // keep the elliptic path small.
  [[gnu::noinline]] void at_universal(double t, Vector3d& r, Vector3d& v, double& rn) const;
};

// The anomaly x with its sine and cosine.
inline Anomaly anomaly(double x) { return {x, std::sin(x), std::cos(x)}; }

// The anomaly a + d from a with its sine and cosine rotated (no trig call for small d).
inline Anomaly shifted(const Anomaly& a, double d) {
  if (std::fabs(d) > 0.05) return anomaly(a.x + d);
  double sd, cd;
  small_sincos(d, sd, cd);
  return {a.x + d, a.s * cd + a.c * sd, a.c * cd - a.s * sd};
}

}  // namespace apsis::compute
