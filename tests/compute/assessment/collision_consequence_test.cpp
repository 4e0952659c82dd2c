// Tests of compute/assessment/collision_consequence: CARA's CollisionConsequenceNumPieces unit
// test (nasa/CARA_Analysis_Tools, CollisionConsequenceNumPieces_UnitTest.m test01) and the
// breakup model's closed form.
#include "compute/assessment/collision_consequence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compute/core/input_error.h"

namespace apsis::compute {
namespace {

TEST(CollisionConsequence, CaraUnitTest) {
  // Primary 2000 kg at 10 km/s against secondaries of 0, 0.01, 1.6, 1000, 3000 kg: catastrophic
  // 0 0 0 1 1, fragments of 5 cm and larger 0 17 755 6801 9977 (exact, as CARA's verifyEqual).
  const double secondary[] = {0, 0.01, 1.6, 1000, 3000};
  const bool catastrophic[] = {false, false, false, true, true};
  const long long pieces[] = {0, 17, 755, 6801, 9977};
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(secondary[i]);
    const CollisionConsequence c =
        collision_consequence({2000.0, "test"}, {secondary[i], "test"}, 10000);
    EXPECT_TRUE(c.known);
    EXPECT_EQ(c.catastrophic, catastrophic[i]);
    EXPECT_EQ(c.fragments, pieces[i]);
  }
}

TEST(CollisionConsequence, ClosedFormAndThresholdEdge) {
  // 1.6 kg on 2000 kg at 10 km/s is exactly 40 J/g: not above it, so not catastrophic, and
  // M = 1.6 (10)^2 = 160 kg (km/s)^2, N = 0.1 M^0.75 0.05^-1.71.
  const CollisionConsequence c = collision_consequence({2000.0, "a"}, {1.6, "b"}, 10000);
  EXPECT_DOUBLE_EQ(c.specific_energy_j_per_kg, 40000);
  EXPECT_FALSE(c.catastrophic);
  EXPECT_DOUBLE_EQ(c.big_m, 160);
  EXPECT_EQ(c.fragments, std::llround(0.1 * std::pow(160.0, 0.75) * std::pow(0.05, -1.71)));
  // The larger mass divides, whichever object it is: swapping the masses changes nothing.
  const CollisionConsequence s = collision_consequence({1.6, "a"}, {2000.0, "b"}, 10000);
  EXPECT_EQ(s.fragments, c.fragments);
  EXPECT_EQ(s.catastrophic, c.catastrophic);
  // Catastrophic: M is the sum of the masses; 10 cm fragments by Lc^-1.71.
  const CollisionConsequence t = collision_consequence({500.0, "a"}, {100.0, "b"}, 7000, 0.10);
  EXPECT_TRUE(t.catastrophic);
  EXPECT_EQ(t.fragments, std::llround(0.1 * std::pow(600.0, 0.75) * std::pow(0.10, -1.71)));
}

TEST(CollisionConsequence, UnknownMassIsStatedAndBadMassRefused) {
  const CollisionConsequence c = collision_consequence({2000.0, "--mass-primary"}, {}, 10000);
  EXPECT_FALSE(c.known);
  EXPECT_NE(c.text.find("secondary's mass is not known"), std::string::npos) << c.text;
  EXPECT_THROW(collision_consequence({-1.0, "--mass-primary"}, {1.0, "x"}, 10000), InputError);
}

}  // namespace
}  // namespace apsis::compute
