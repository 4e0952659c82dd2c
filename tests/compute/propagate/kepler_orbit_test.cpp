// Tests of compute/propagate/kepler_orbit.h (the fast Kepler motion of mc_twobody's trials)
// against propagate_two_body (universal variables, compute/propagate/two_body.h, itself tested
// against closed forms in two_body_test.cpp): the same state at every time of a revolution for
// circular, LEO, Molniya-like and near-parabolic orbits, from a cold and from a warm start, and
// the unbound fall-back.
#include "compute/propagate/kepler_orbit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compute/propagate/kepler_elements.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {
namespace {

// Position within 1 mm and velocity within 1 um/s of propagate_two_body: Kepler's equation is
// solved to 1e-13 rad (micrometres even in GEO); both routines round at ~1e-15 of |r|.
constexpr double kPosTol = 1e-3;  // [m]
constexpr double kVelTol = 1e-6;  // [m/s]

void expect_matches_universal(const CartesianState& s0, double t, const Vector3d& r,
                              const Vector3d& v, double rn, const char* what) {
  const CartesianState ref = propagate_two_body(s0, t);
  EXPECT_LT((r - ref.r).norm(), kPosTol) << what << " t = " << t;
  EXPECT_LT((v - ref.v).norm(), kVelTol) << what << " t = " << t;
  EXPECT_NEAR(rn, ref.r.norm(), kPosTol) << what << " t = " << t;
}

TEST(KeplerOrbit, AgreesWithUniversalVariablesOverARevolution) {
  const struct {
    KeplerElements k;
    const char* what;
  } orbits[] = {
      {{42164137.0, 0.0, 0.0, 0.0, 0.0, 0.0}, "GEO, e = 0"},
      {{7078137.0, 0.001, 1.7, 0.3, 0.5, 0.2}, "LEO, e = 0.001"},
      {{7078137.0, 0.1, 1.0, 0.3, 0.5, 2.9}, "LEO, e = 0.1"},
      {{26600000.0, 0.74, 1.1, 4.0, 4.7, 0.0}, "Molniya, e = 0.74"},
      {{2.0e8, 0.95, 0.5, 1.0, 2.0, -2.5}, "e = 0.95 (not moderate: Newton)"},
  };
  for (const auto& o : orbits) {
    const CartesianState s0 = cartesian_from_elements(o.k);
    const KeplerOrbit orbit(s0.r, s0.v);
    ASSERT_TRUE(orbit.elliptic) << o.what;
    EXPECT_EQ(orbit.moderate, o.k.e < 0.9) << o.what;
    // Period and perigee against the two-body routine and the elements (relative 1e-12).
    EXPECT_NEAR(orbit.period() / orbital_period(s0), 1.0, 1e-12) << o.what;
    EXPECT_NEAR(orbit.perigee() / (o.k.a * (1 - o.k.e)), 1.0, 1e-9) << o.what;
    const double p = orbit.period();
    for (int j = -40; j <= 40; ++j) {
      const double t = p * j / 37.0;  // over a revolution each way, off the period's grid
      // Cold start: the guess n t, as mc_twobody's nominal anomalies start.
      Anomaly k = anomaly(orbit.n * t);
      Vector3d r, v;
      double rn;
      orbit.at(t, k, r, v, rn);
      expect_matches_universal(s0, t, r, v, rn, o.what);
      // Warm start: one Halley step from 1e-5 rad off the solution settles it (the trials'
      // path), and shifted() rotates the sine and cosine as a trig call would (to 1e-13: the pair
      // carries the rounding of the rotations of the Newton steps).
      Anomaly w = shifted(k, 1e-5);
      EXPECT_NEAR(w.s, std::sin(k.x + 1e-5), 1e-13);
      EXPECT_NEAR(w.c, std::cos(k.x + 1e-5), 1e-13);
      double dx;
      orbit.step(t, w, dx, true);
      EXPECT_LT(std::fabs(dx), 2e-5);
      if (orbit.moderate) {
        orbit.state(t, w, r, v, rn);
        expect_matches_universal(s0, t, r, v, rn, o.what);
      }
    }
  }
}

TEST(KeplerOrbit, SmallSinCosAndUnboundFallBack) {
  for (double d = -0.05; d <= 0.05; d += 0.00137) {
    double s, c;
    small_sincos(d, s, c);
    EXPECT_NEAR(s, std::sin(d), 1e-17) << d;
    EXPECT_NEAR(c, std::cos(d), 1e-16) << d;
  }
  // Above escape speed: universal variables, exactly propagate_two_body.
  const CartesianState h{Vector3d(7e6, 0, 0), Vector3d(0, 12e3, 0)};
  const KeplerOrbit orbit(h.r, h.v);
  EXPECT_FALSE(orbit.elliptic);
  EXPECT_TRUE(std::isinf(orbit.period()));
  for (const double t : {-3600.0, -10.0, 5.0, 7200.0}) {
    Anomaly k;
    Vector3d r, v;
    double rn;
    orbit.at(t, k, r, v, rn);
    const CartesianState ref = propagate_two_body(h, t);
    EXPECT_EQ(r, ref.r);
    EXPECT_EQ(v, ref.v);
  }
}

}  // namespace
}  // namespace apsis::compute
