#include "vfreg/geometry/polyline.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "support/allocation_counter.hpp"

namespace vfreg::geometry {
namespace {

Points circle_arc(double r, double angle, int n) {
  Points p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = angle * i / (n - 1);
    p.row(i) << r * std::cos(a), r * std::sin(a), 0.1 * a;
  }
  return p;
}

TEST(Polyline, ArcLengthOfAStraightLine) {
  const Points line{{0, 0, 0}, {1, 0, 0}, {1.5, 0, 0}, {4, 0, 0}};
  EXPECT_DOUBLE_EQ(arc_length(line), 4.0);
  const Eigen::VectorXd s = cumulative_arc_length(line);
  EXPECT_DOUBLE_EQ(s[2], 1.5);
}

TEST(Polyline, ResamplingIsUniformInArcLength) {
  const Points arc = circle_arc(20.0, 2.0, 57);  // unevenly long segments would also do
  const Points r = resample_polyline(arc, 0.5);
  const double total = arc_length(arc);
  const auto n = r.rows() - 1;
  EXPECT_NEAR(total / n, 0.5, 0.5 / n);
  EXPECT_LT((r.row(0) - arc.row(0)).norm(), 1e-12);
  EXPECT_LT((r.row(n) - arc.row(arc.rows() - 1)).norm(), 1e-12);
  double prev = 0.0;
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double s = closest_point_on_polyline(arc, r.row(k).transpose()).arc_length;
    EXPECT_NEAR(s - prev, total / n, 1e-6 * total / n) << "sample " << k;
    prev = s;
  }
}

TEST(Polyline, ResamplingAStraightLineGivesEqualChords) {
  const Points line{{0, 0, 0}, {0.3, 0.3, 0}, {2, 2, 0}, {10, 10, 0}};
  const Points r = resample_polyline(line, 0.25);
  const double step = (r.row(1) - r.row(0)).norm();
  for (Eigen::Index k = 1; k < r.rows(); ++k)
    EXPECT_NEAR((r.row(k) - r.row(k - 1)).norm(), step, 1e-12);
}

TEST(Polyline, ClosestPointParameterAndTangent) {
  const Points l{{0, 0, 0}, {10, 0, 0}, {10, 10, 0}};
  PolylinePoint p = closest_point_on_polyline(l, {4, 3, 2});
  EXPECT_TRUE(p.point.isApprox(Vec3(4, 0, 0)));
  EXPECT_EQ(p.segment, 0);
  EXPECT_DOUBLE_EQ(p.t, 0.4);
  EXPECT_DOUBLE_EQ(p.arc_length, 4.0);
  EXPECT_TRUE(p.tangent.isApprox(Vec3(1, 0, 0)));
  EXPECT_DOUBLE_EQ(p.distance, std::sqrt(13.0));
  p = closest_point_on_polyline(l, {12, 7, 0});
  EXPECT_EQ(p.segment, 1);
  EXPECT_DOUBLE_EQ(p.arc_length, 17.0);
  EXPECT_TRUE(p.tangent.isApprox(Vec3(0, 1, 0)));
  p = closest_point_on_polyline(l, {-3, -4, 0});
  EXPECT_DOUBLE_EQ(p.distance, 5.0);
  EXPECT_DOUBLE_EQ(p.arc_length, 0.0);
}

TEST(Polyline, ClosestPointIsRealTimeSafe) {
  const Points arc = circle_arc(20.0, 2.0, 300);
  double sum = 0;
  testing::AllocationScope scope;
  for (int k = 0; k < 100; ++k) sum += closest_point_on_polyline(arc, Vec3(k * 0.1, 5, 0)).distance;
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(sum, 0);
  EXPECT_EQ(closest_point_on_polyline(Points(1, 3), Vec3::Zero()).segment, -1);
}

TEST(Polyline, RejectsBadInput) {
  EXPECT_THROW(resample_polyline(Points(1, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(resample_polyline(Points::Zero(3, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(resample_polyline(circle_arc(1, 1, 5), 0.0), std::invalid_argument);
  EXPECT_THROW(resample_polyline(circle_arc(1, 1, 5), 1e-12), std::invalid_argument);
  Points nan = circle_arc(1, 1, 5);
  nan(2, 0) = std::nan("");
  EXPECT_THROW(resample_polyline(nan, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
