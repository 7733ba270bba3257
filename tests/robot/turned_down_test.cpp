// The server link's bounded record of the versions it would not render: each counted once, the
// highest numbers remembered (and anything below the highest forgotten taken as turned down),
// the latest suspect ones listed with their reasons capped at a UTF-8 boundary.

#include <gtest/gtest.h>

#include <string>

#include "turned_down.hpp"

namespace vfreg::robot::app {
namespace {

TEST(ServerLinkTurnedDown, EachVersionIsTurnedDownOnce) {
  TurnedDown t;
  EXPECT_FALSE(t.contains(3));
  EXPECT_TRUE(t.refuse(3));
  EXPECT_FALSE(t.refuse(3));
  EXPECT_FALSE(t.suspect(3, "late"));  // refused already: not listed as suspect too
  EXPECT_TRUE(t.suspect(5, "gap 0.001"));
  EXPECT_FALSE(t.suspect(5, "gap 0.001"));
  EXPECT_TRUE(t.contains(3));
  EXPECT_TRUE(t.contains(5));
  EXPECT_FALSE(t.contains(4));
  EXPECT_FALSE(t.contains(6));
  ASSERT_EQ(t.listed().size(), 1u);
  EXPECT_EQ(t.listed()[0].version, 5);
  EXPECT_EQ(t.listed()[0].reason, "gap 0.001");
  EXPECT_EQ(t.suspect_not_listed(), 0);
}

TEST(ServerLinkTurnedDown, MemoryIsBoundedAndLookupsStayOnTheSafeSide) {
  TurnedDown t;
  // Every other version of 1..299 suspect (150), then 300..399 refused (100).
  for (int v = 1; v < 300; v += 2) EXPECT_TRUE(t.suspect(v, "gap"));
  for (int v = 300; v < 400; ++v) EXPECT_TRUE(t.refuse(v));
  for (int v = 336; v < 400; ++v) EXPECT_TRUE(t.contains(v)) << v;  // the highest 64: exact
  for (int v = 1; v < 336; ++v) EXPECT_TRUE(t.contains(v)) << v;    // below: turned down
  EXPECT_FALSE(t.contains(400));
  EXPECT_FALSE(t.contains(0));  // the a-priori model is never below the floor
  EXPECT_FALSE(t.refuse(2));    // nor counted again
  EXPECT_TRUE(t.refuse(400));
  ASSERT_EQ(t.listed().size(), TurnedDown::kListed);
  EXPECT_EQ(t.listed().front().version, 299 - 2 * 63);  // the latest 64, in the order seen
  EXPECT_EQ(t.listed().back().version, 299);
  EXPECT_EQ(t.suspect_not_listed(), 150 - 64);
}

TEST(ServerLinkTurnedDown, ReasonsAreCappedAtACharacterBoundary) {
  EXPECT_EQ(cap_reason("short", 300), "short");
  EXPECT_EQ(cap_reason("abcdefgh", 8), "abcdefgh");
  EXPECT_EQ(cap_reason("abcdefghi", 8), "abcde…");  // "…" is 3 bytes
  // "σ" is 2 bytes; 5 bytes at most are kept before "…".
  EXPECT_EQ(cap_reason("aσσσσ", 8), "aσσ…");  // 5 bytes: the cut falls between characters
  EXPECT_EQ(cap_reason("σσσσσ", 8), "σσ…");   // 4 bytes, not half of the third "σ"
  EXPECT_EQ(cap_reason("abcdef", 2), "");
  TurnedDown t;
  t.suspect(1, std::string(1000, 'x'));
  EXPECT_EQ(t.listed()[0].reason.size(), TurnedDown::kReasonBytes);
}

}  // namespace
}  // namespace vfreg::robot::app
