// The region an adaptive exploration may touch (explore_region.hpp): depth and containment with a
// margin on a square, either orientation and a non-convex L, and the polygons it refuses.

#include "vfreg/robot/planning/explore_region.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "explore_fixture.hpp"

namespace vfreg::robot {
namespace {

using V2 = Eigen::Vector2d;

TEST(ExploreRegion, ASquareLessItsMarginInEitherOrientation) {
  const Points2 ccw = testing::square_m(0.02);
  const Points2 cw = ccw.colwise().reverse();
  for (const Points2& p : {ccw, cw}) {
    const ExploreRegion r(p, 0.005);
    EXPECT_NEAR(r.depth(V2(0, 0)), 0.02, 1e-12);
    EXPECT_NEAR(r.depth(V2(0.019, 0.0)), 0.001, 1e-12);
    EXPECT_NEAR(r.depth(V2(0.03, 0.0)), -0.01, 1e-12);
    EXPECT_TRUE(r.contains(V2(0.015, 0.015)));  // exactly the margin from two edges
    EXPECT_FALSE(r.contains(V2(0.0151, 0.0)));
    EXPECT_FALSE(r.contains(V2(0.0, -0.017)));
    EXPECT_FALSE(r.contains(V2(0.1, 0.1)));
  }
}

TEST(ExploreRegion, ANonConvexLKeepsItsNotchOut) {
  Points2 l(6, 2);  // 40 × 40 mm less its upper right 20 × 20 mm quarter
  l << 0, 0, 0.04, 0, 0.04, 0.02, 0.02, 0.02, 0.02, 0.04, 0, 0.04;
  const ExploreRegion r(std::move(l), 0.002);
  EXPECT_TRUE(r.contains(V2(0.03, 0.01)));
  EXPECT_TRUE(r.contains(V2(0.01, 0.03)));
  EXPECT_FALSE(r.contains(V2(0.03, 0.03)));    // in the notch (inside the convex hull)
  EXPECT_FALSE(r.contains(V2(0.021, 0.021)));  // within the margin of the notch's corner
  EXPECT_NEAR(r.depth(V2(0.03, 0.03)), -0.01, 1e-12);
}

std::string message_of(const Points2& p, double margin) {
  try {
    ExploreRegion r(p, margin);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ExploreRegion, RefusesTooFewPointsNaNNoAreaAndASwallowingMargin) {
  EXPECT_NE(message_of(testing::square_m(0.02).topRows(2), 0.0).find("2 points (at least 3)"),
            std::string::npos);
  Points2 nan = testing::square_m(0.02);
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message_of(nan, 0.0).find("NaN"), std::string::npos);
  Points2 flat(3, 2);
  flat << 0, 0, 0.01, 0, 0.02, 0;
  EXPECT_NE(message_of(flat, 0.0).find("no area"), std::string::npos);
  EXPECT_NE(message_of(testing::square_m(0.02), -0.001).find("margin"), std::string::npos);
  // A 40 mm square's deepest point is 20 mm in: a 20 mm margin leaves nothing.
  EXPECT_NE(message_of(testing::square_m(0.02), 0.02).find("swallows the region"),
            std::string::npos);
  EXPECT_EQ(message_of(testing::square_m(0.02), 0.019), "");
}

}  // namespace
}  // namespace vfreg::robot
