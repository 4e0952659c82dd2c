// Tests of compute/time/epoch.h: calendar and day-of-year forms, impossible dates, arithmetic.
#include "compute/time/epoch.h"

#include <gtest/gtest.h>

namespace apsis::compute {
namespace {

TEST(Epoch, CalendarAndDayOfYearAgree) {
  // 2017-033 is 2017-02-02 (Omitron test case 07's TCA).
  const auto a = parse_epoch("2017-033T23:14:54.330");
  const auto b = parse_epoch("2017-02-02T23:14:54.330");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->seconds, b->seconds);
  EXPECT_NEAR(a->fraction, 0.330, 1e-12);
  EXPECT_EQ(a->iso(3), "2017-02-02T23:14:54.330");
}

TEST(Epoch, J2000AndUnix) {
  const auto e = parse_epoch("2000-01-01T00:00:00");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->seconds, 0);
  EXPECT_DOUBLE_EQ(e->julian_date(), 2451544.5);
  EXPECT_EQ(parse_epoch("1970-01-01T00:00:00")->unix_seconds(), 0);
  // 2010-03-13T22:37:52 UTC = 1268519872 Unix seconds (date -d @1268519872 -u).
  EXPECT_EQ(parse_epoch("2010-03-13T22:37:52.618")->unix_seconds(), 1268519872);
}

TEST(Epoch, RejectsImpossibleDates) {
  std::string why;
  EXPECT_FALSE(parse_epoch("2010-04-31T22:37:52.618", &why));
  EXPECT_NE(why.find("non-existent date 2010-04-31"), std::string::npos) << why;
  EXPECT_FALSE(parse_epoch("2023-366T00:00:00", &why));  // 2023 is not a leap year
  EXPECT_TRUE(parse_epoch("2024-366T00:00:00"));
  EXPECT_FALSE(parse_epoch("2021-02-29T00:00:00"));
  EXPECT_FALSE(parse_epoch("2021-13-01T00:00:00"));
  EXPECT_FALSE(parse_epoch("2021-01-01T24:00:00"));
  EXPECT_FALSE(parse_epoch("2021-01-01T23:60:00"));
  EXPECT_FALSE(parse_epoch("2021-01-01"));
  EXPECT_FALSE(parse_epoch("2021-01-01T00:00:00.", &why));
  EXPECT_FALSE(parse_epoch("2021-01-01T00:00:00 junk"));
  EXPECT_FALSE(parse_epoch(""));
}

TEST(Epoch, FractionsAndRounding) {
  const auto e = parse_epoch("2023-07-05T14:13:59.000000");  // six digits (CSpOC)
  ASSERT_TRUE(e);
  EXPECT_EQ(parse_epoch("2023-07-05T14:13:59.9996")->iso(3), "2023-07-05T14:14:00.000");
  const Epoch later = e->plus(86400.5);
  EXPECT_DOUBLE_EQ(later.seconds_since(*e), 86400.5);
  EXPECT_EQ(later.iso(1), "2023-07-06T14:13:59.5");
  EXPECT_TRUE(parse_epoch("2023-07-05T14:13:59Z"));
}

}  // namespace
}  // namespace apsis::compute
