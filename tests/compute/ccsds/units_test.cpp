// Tests of compute/ccsds/units.h: the CCSDS unit syntax and conversions to SI.
#include "compute/ccsds/units.h"

#include <gtest/gtest.h>

namespace apsis::compute {
namespace {

TEST(Units, ConversionsToSi) {
  EXPECT_DOUBLE_EQ(parse_unit("km")->to_si, 1e3);
  EXPECT_DOUBLE_EQ(parse_unit("km/s")->to_si, 1e3);
  EXPECT_DOUBLE_EQ(parse_unit("km**2")->to_si, 1e6);
  EXPECT_DOUBLE_EQ(parse_unit("d")->to_si, 86400.0);
  EXPECT_DOUBLE_EQ(parse_unit("%")->to_si, 0.01);
  const auto u = parse_unit("m**3/(kg*s)");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->length, 3);
  EXPECT_EQ(u->mass, -1);
  EXPECT_EQ(u->time, -1);
  const auto w = parse_unit("W/kg");  // m^2/s^3
  EXPECT_EQ(w->length, 2);
  EXPECT_EQ(w->time, -3);
  EXPECT_EQ(w->mass, 0);
  EXPECT_EQ(parse_unit("m**4/kg**2")->mass, -2);
}

TEST(Units, Dimensions) {
  EXPECT_TRUE(parse_unit("m")->same_dimension(*parse_unit("km")));
  EXPECT_FALSE(parse_unit("m")->same_dimension(*parse_unit("m/s")));
  EXPECT_EQ(parse_unit("m")->dimension_name(), "a length");
  EXPECT_EQ(parse_unit("m/s")->dimension_name(), "a velocity");
}

TEST(Units, RejectsJunk) {
  std::string why;
  EXPECT_FALSE(parse_unit("furlong", &why));
  EXPECT_NE(why.find("furlong"), std::string::npos);
  EXPECT_FALSE(parse_unit("m**", &why));
  EXPECT_FALSE(parse_unit("(m", &why));
  EXPECT_FALSE(parse_unit("m)", &why));
  EXPECT_FALSE(parse_unit("", &why));
  EXPECT_FALSE(parse_unit("m s", &why));
}

}  // namespace
}  // namespace apsis::compute
