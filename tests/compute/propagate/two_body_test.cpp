// Tests of compute/propagate: a full period returns to the start; energy and angular momentum
// are conserved; elements give the expected radius and speed (vis-viva).
#include "compute/propagate/two_body.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compute/propagate/kepler_elements.h"

namespace apsis::compute {
namespace {

TEST(TwoBody, PeriodicAndConservative) {
  const KeplerElements k{7078137.0, 0.1, 1.0, 0.3, 0.5, 0.2};
  const CartesianState s0 = cartesian_from_elements(k);
  // Vis-viva: v^2 = mu (2/r - 1/a).
  EXPECT_NEAR(s0.v.squaredNorm(), kMuEarth * (2 / s0.r.norm() - 1 / k.a), 1e-6);
  const double period = orbital_period(s0);
  EXPECT_NEAR(period, 2 * kPi * std::sqrt(std::pow(k.a, 3) / kMuEarth), 1e-6);
  const CartesianState s1 = propagate_two_body(s0, period);
  EXPECT_LT((s1.r - s0.r).norm(), 1e-3);  // [m] after one revolution
  const CartesianState s2 = propagate_two_body(s0, 0.37 * period);
  const double e0 = 0.5 * s0.v.squaredNorm() - kMuEarth / s0.r.norm();
  const double e2 = 0.5 * s2.v.squaredNorm() - kMuEarth / s2.r.norm();
  EXPECT_NEAR(e2 / e0, 1.0, 1e-12);
  EXPECT_NEAR((s2.r.cross(s2.v) - s0.r.cross(s0.v)).norm() / s0.r.cross(s0.v).norm(), 0, 1e-12);
  // Backwards undoes forwards.
  const CartesianState back = propagate_two_body(s2, -0.37 * period);
  EXPECT_LT((back.r - s0.r).norm(), 1e-4);
}

TEST(TwoBody, GeoAndHyperbolic) {
  const KeplerElements geo{42164137.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const CartesianState s = cartesian_from_elements(geo);
  const CartesianState q = propagate_two_body(s, orbital_period(s) / 4);
  EXPECT_NEAR(q.r.y(), geo.a, 1e-3);                            // a quarter turn counter-clockwise
  CartesianState h{Vector3d(7e6, 0, 0), Vector3d(0, 12e3, 0)};  // above escape speed
  EXPECT_TRUE(std::isinf(orbital_period(h)));
  const CartesianState h1 = propagate_two_body(h, 3600);
  const double e0 = 0.5 * h.v.squaredNorm() - kMuEarth / h.r.norm();
  const double e1 = 0.5 * h1.v.squaredNorm() - kMuEarth / h1.r.norm();
  EXPECT_NEAR(e1 / e0, 1.0, 1e-10);
}

}  // namespace
}  // namespace apsis::compute
