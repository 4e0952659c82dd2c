// Tests of compute/propagate/equinoctial.h: round trips in both sets, two-body motion as a
// drift of the mean longitude (against the universal-variable propagator), and the singularities.
#include "compute/propagate/equinoctial.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compute/propagate/kepler_elements.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {
namespace {

Vector6d state(const CartesianState& s) {
  Vector6d x;
  x << s.r, s.v;
  return x;
}

TEST(Equinoctial, RoundTripsInBothSets) {
  const double deg = kPi / 180;
  for (const double inc : {0.5, 28.5, 98.2, 170.0}) {
    const auto s = cartesian_from_elements({7e6, 0.02, inc * deg, 1.1, 2.2, 0.7});
    const double fr = inc > 90 ? -1.0 : 1.0;
    const auto e = equinoctial_from_cartesian(state(s), kMuEarth, fr);
    ASSERT_TRUE(e) << inc;
    const Vector6d back = cartesian_from_equinoctial(*e, kMuEarth, fr);
    EXPECT_LT((back.head<3>() - s.r).norm(), 1e-6) << inc;  // [m]
    EXPECT_LT((back.tail<3>() - s.v).norm(), 1e-9) << inc;  // [m/s]
    // Eccentricity and semi-major axis from the elements.
    EXPECT_NEAR(std::hypot((*e)(1), (*e)(2)), 0.02, 1e-12);
    EXPECT_NEAR(std::cbrt(kMuEarth / ((*e)(0) * (*e)(0))), 7e6, 1e-3);
  }
}

TEST(Equinoctial, TwoBodyMotionIsAMeanLongitudeDrift) {
  const auto s = cartesian_from_elements({2.6e7, 0.3, 0.9, 0.4, 1.3, 2.0});
  const auto e = *equinoctial_from_cartesian(state(s));
  Equinoctial later = e;
  later(5) += e(0) * 5000.0;  // 5000 s
  const CartesianState kepler = propagate_two_body(s, 5000.0);
  EXPECT_LT((cartesian_from_equinoctial(later).head<3>() - kepler.r).norm(), 1e-4);
}

TEST(Equinoctial, NoElementsWhereTheSetIsSingularOrTheOrbitUnbound) {
  Vector6d retro;
  retro << 7e6, 0, 0, 0, -7500, 0;  // i = 180 deg exactly
  EXPECT_FALSE(equinoctial_from_cartesian(retro));
  EXPECT_TRUE(equinoctial_from_cartesian(retro, kMuEarth, -1.0));
  Vector6d hyper;
  hyper << 7e6, 0, 0, 0, 12e3, 0;
  EXPECT_FALSE(equinoctial_from_cartesian(hyper));
}

}  // namespace
}  // namespace apsis::compute
