// compute/history/event_key.h: event ids, the shard hash and the grouping rule.
#include "compute/history/event_key.h"

#include <gtest/gtest.h>

#include <set>

namespace apsis::compute {
namespace {

Epoch at(const char* iso) { return *parse_epoch(iso); }

TEST(EventKey, Fnv1aMatchesThePublishedTestVectors) {
  // FNV-1a 64-bit test vectors of the reference implementation's test suite
  // (http://www.isthe.com/chongo/src/fnv/test_fnv.c): "", "a", "foobar".
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ull);
}

TEST(EventKey, ShardIsTheHashModuloTheCount) {
  EXPECT_EQ(shard_of("foobar", 1), 0);
  EXPECT_EQ(shard_of("foobar", 7), static_cast<int>(0x85944171f73967e8ull % 7));
  // Every shard gets some of 200 ids (the hash spreads them).
  std::set<int> seen;
  for (int i = 0; i < 200; ++i) seen.insert(shard_of("event" + std::to_string(i), 8));
  EXPECT_EQ(seen.size(), 8u);
}

TEST(EventKey, IdIsAFileNameBuiltFromDesignatorsAndTca) {
  EXPECT_EQ(event_id("12345", "1999-025A", at("2027-03-14T09:26:53.589")),
            "12345_1999-025A_20270314T092653Z");
  // Free text, path separators and markup never reach a file name.
  const std::string id = event_id("../../etc/passwd", "<b>x</b> *y*", at("2027-03-14T00:00:00"));
  EXPECT_EQ(id.find('/'), std::string::npos);
  EXPECT_EQ(id.find('.'), std::string::npos);
  EXPECT_EQ(id.find('<'), std::string::npos);
  EXPECT_EQ(sanitise_designator(""), "unknown");
  EXPECT_EQ(sanitise_designator("///"), "unknown");
  EXPECT_EQ(sanitise_designator(std::string(100, 'A')).size(), 40u);
}

TEST(EventKey, GroupsByPairAndTcaWindowInCreationOrder) {
  // Three CDMs of one approach (TCA drifting 400 s each, always within 600 s of the latest),
  // one of the same pair a day later, one of another pair at the same TCA; given out of order.
  const std::vector<GroupingKey> cdms = {
      {"A", "B", at("2027-01-01T00:13:20"), at("2026-12-29T00:00:00")},  // 0: third of 1st
      {"A", "B", at("2027-01-01T00:00:00"), at("2026-12-27T00:00:00")},  // 1: first
      {"A", "C", at("2027-01-01T00:00:00"), at("2026-12-27T00:00:00")},  // 2: other pair
      {"A", "B", at("2027-01-01T00:06:40"), at("2026-12-28T00:00:00")},  // 3: second
      {"A", "B", at("2027-01-02T00:00:00"), at("2026-12-28T00:00:00")},  // 4: a day later
  };
  const auto groups = group_keys(cdms, 600);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], (std::vector<size_t>{1, 3, 0}));  // the drift chains (each within 600 s)
  EXPECT_EQ(groups[1], (std::vector<size_t>{2}));
  EXPECT_EQ(groups[2], (std::vector<size_t>{4}));
}

}  // namespace
}  // namespace apsis::compute
