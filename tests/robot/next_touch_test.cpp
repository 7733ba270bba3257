// The next touch (next_touch.hpp): on a flat tissue it goes where the curve's error is, the
// nearer of two equal gains (travel time counts), never outside the region less its margin
// (random probes, curves and regions, fixed seeds) or its edge margin from the tissue's edge,
// to a slope rather than more of a flat patch
// when the contacts so far leave the pose free; no candidates off the tissue, so the stop rule
// calls the region exhausted; bad input.

#include "vfreg/robot/planning/next_touch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "explore_fixture.hpp"
#include "vfreg/robot/planning/explore_stop.hpp"

namespace vfreg::robot {
namespace {

using geometry::Points;
using geometry::Vec3;
using V2 = Eigen::Vector2d;

const testing::Height kFlat = [](double, double) { return 0.0; };

// The distance (m) from the plan's predicted contacts to the nearest of the curve's samples
// [first, last).
double distance_to(const TouchPlan& p, const Points& curve_m, Eigen::Index first,
                   Eigen::Index last) {
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = first; i < last; ++i)
    d = std::min(d, (p.contacts.points.rowwise() - curve_m.row(i)).rowwise().norm().minCoeff());
  return d;
}

TEST(NextTouch, GoesWhereTheCurvesErrorIs) {
  // 41 samples from x = −20 to 20 mm; 2 mm error beyond x = 10 mm, 0.12 mm elsewhere.
  const Points curve = testing::line_mm(kFlat, -20, 20, 0, 41);
  Eigen::VectorXd err = Eigen::VectorXd::Constant(41, 0.12);
  err.tail(10).setConstant(2.0);
  const auto f = testing::fixture_on(kFlat, curve, err);
  const ExploreRegion region(testing::square_m(0.025), 0.002);
  TouchState s;
  s.probe_m = Vec3(0, 0, 0.01);
  const NextTouch n = plan_next_touch(*f, region, s);
  ASSERT_TRUE(n.best);
  EXPECT_GT(n.candidates, 100);
  EXPECT_LT(distance_to(*n.best, f->curve, 31, 41), 0.002);
  EXPECT_GT(n.best->contacts.points.col(0).mean(), 0.009);
  EXPECT_GT(n.best->gain.local_m2, 0.0);
  EXPECT_EQ(n.best->gain.pose_m2, 0.0);  // no contacts yet
  EXPECT_GE(n.max_gain_m2, n.best->gain.total_m2());
  // Its figures add up: 5 mm/s to the start, 1 mm/s along, 2 s per touch.
  const TouchPlan& p = *n.best;
  EXPECT_NEAR(p.travel_s, (p.contacts.points.row(0).transpose() - s.probe_m).norm() / 0.005, 1e-9);
  EXPECT_NEAR(p.scan_s, p.path_m / 0.001, 1e-9);
  EXPECT_DOUBLE_EQ(p.overhead_s, 2.0);
  EXPECT_NEAR(p.score_m2_s(), p.gain.total_m2() / (p.travel_s + p.scan_s + 2.0), 1e-18);
  if (!p.single_touch()) {
    EXPECT_NEAR(p.path_m, 0.010, 1e-6);
  }
}

TEST(NextTouch, OfTwoEqualGainsTheNearerOne) {
  // The same error at both ends of the curve; the probe far out on either side.
  const Points curve = testing::line_mm(kFlat, -20, 20, 0, 41);
  Eigen::VectorXd err = Eigen::VectorXd::Constant(41, 0.12);
  err.head(6).setConstant(2.0), err.tail(6).setConstant(2.0);
  const auto f = testing::fixture_on(kFlat, curve, err);
  const ExploreRegion region(testing::square_m(0.025), 0.002);
  for (double side : {-1.0, 1.0}) {
    TouchState s;
    s.probe_m = Vec3(side * 0.06, 0.0, 0.01);
    const NextTouch n = plan_next_touch(*f, region, s);
    ASSERT_TRUE(n.best);
    EXPECT_GT(side * n.best->contacts.points.col(0).mean(), 0.012) << side;
    // It is driven from its end nearer the probe.
    EXPECT_LE((n.best->contacts.points.row(0).transpose() - s.probe_m).norm(),
              (n.best->contacts.points.bottomRows(1).transpose() - s.probe_m).norm() + 1e-12);
  }
}

TEST(NextTouch, NeverLeavesTheRegionLessItsMargin) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 25; ++trial) {
    // A random polygon: the hull of 6 points, or a star (not convex) round a random centre.
    Points2 poly;
    if (trial % 2 == 0) {
      Points2 p(6, 2);
      for (int k = 0; k < 6; ++k) p.row(k) << 0.028 * u(rng), 0.028 * u(rng);
      poly = convex_hull(p);
    } else {
      poly.resize(10, 2);
      const V2 c(0.008 * u(rng), 0.008 * u(rng));
      for (int k = 0; k < 10; ++k) {
        const double a = std::numbers::pi * k / 5,
                     r = (k % 2 ? 0.010 : 0.020) * (1.0 + 0.2 * u(rng));
        poly.row(k) << c.x() + r * std::cos(a), c.y() + r * std::sin(a);
      }
    }
    const double margin = 0.001 + 0.002 * (u(rng) + 1.0);
    std::unique_ptr<ExploreRegion> region;
    try {
      region = std::make_unique<ExploreRegion>(poly, margin);
    } catch (const std::invalid_argument&) {
      continue;  // a hull too thin for its margin
    }
    const Points curve = testing::line_mm(kFlat, 25 * u(rng), 25 * u(rng), 20 * u(rng), 30);
    Eigen::VectorXd err(30);
    for (int i = 0; i < 30; ++i) err[i] = 0.1 + (u(rng) + 1.0);
    const auto f = testing::fixture_on(kFlat, curve, err);
    TouchState s;
    s.probe_m = Vec3(0.05 * u(rng), 0.05 * u(rng), 0.01 + 0.01 * u(rng));
    NextTouchOptions o;
    o.candidate_spacing_m = 0.002;
    const NextTouch n = plan_next_touch(*f, *region, s, o);
    if (!n.best) continue;
    for (const V2& p : {n.best->start_xy_m, n.best->end_xy_m})
      EXPECT_GE(region->depth(p), margin - 1e-12) << "trial " << trial;
    for (Eigen::Index k = 0; k < n.best->contacts.size(); ++k)
      EXPECT_GE(region->depth(n.best->contacts.points.row(k).head<2>().transpose()), margin - 1e-12)
          << "trial " << trial;
  }
}

TEST(NextTouch, KeepsItsEdgeMarginFromTheTissuesEdge) {
  // The region reaches past the tissue (±30 mm); the error is worst at its edge, x = 29 mm.
  const Points curve = testing::line_mm(kFlat, 9, 29, 0, 21);
  Eigen::VectorXd err = Eigen::VectorXd::LinSpaced(21, 0.2, 3.0);
  const auto f = testing::fixture_on(kFlat, curve, err);
  const ExploreRegion region(testing::square_m(0.045), 0.001);
  TouchState s;
  s.probe_m = Vec3(0.035, 0.0, 0.01);
  for (double edge : {0.0, 0.002, 0.004}) {
    NextTouchOptions o;
    o.edge_margin_m = edge;
    const NextTouch n = plan_next_touch(*f, region, s, o);
    ASSERT_TRUE(n.best);
    const double reach = n.best->contacts.points.leftCols<2>().cwiseAbs().maxCoeff();
    EXPECT_LE(reach, 0.030 - edge + 1e-9) << edge;
    EXPECT_GT(reach, 0.030 - edge - 0.004) << edge;  // as near the worst as the grid allows
  }
}

TEST(NextTouch, WhereTheContactsLeaveThePoseFreeASlopeScoresOverTheFlat) {
  // Flat for x < 10 mm, a 30° slope beyond; the contacts so far a flat patch at x < 0; the curve
  // far off in y, so that only the pose term tells the candidates apart.
  const double t = std::tan(std::numbers::pi / 6);
  const testing::Height h = [t](double x, double) { return x > 10.0 ? t * (x - 10.0) : 0.0; };
  const Points curve = testing::line_mm(h, -25, 25, -25, 51);
  const auto f = testing::fixture_on(h, curve, Eigen::VectorXd::Constant(51, 2.0));
  TouchState s;
  s.contacts.points.resize(121, 3), s.contacts.normals.resize(121, 3);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      s.contacts.points.row(i * 11 + j) << -0.02 + 0.002 * i, -0.01 + 0.002 * j, 0.0,
          s.contacts.normals.row(i * 11 + j) << 0, 0, 1;
  s.probe_m = Vec3(0.004, 0.012, 0.01);  // nearer the flat one
  NextTouchOptions o;
  o.headings = 0;  // single touches: one candidate per centre
  auto at = [&](double x) {
    Points2 tiny(4, 2);  // a 2 mm square round (x, 12 mm): one candidate
    tiny << x - 0.001, 0.011, x + 0.001, 0.011, x + 0.001, 0.013, x - 0.001, 0.013;
    const NextTouch n = plan_next_touch(*f, ExploreRegion(std::move(tiny), 0.0005), s, o);
    EXPECT_EQ(n.candidates, 1);
    return *n.best;
  };
  const TouchPlan flat = at(0.0), slope = at(0.02);
  EXPECT_GT(slope.seconds(), flat.seconds());
  EXPECT_LT(flat.gain.local_m2, 1e-9 * slope.gain.pose_m2 + 1e-30);
  EXPECT_GT(slope.gain.pose_m2, 10.0 * flat.gain.pose_m2);
  EXPECT_GT(slope.score_m2_s(), flat.score_m2_s());  // though it takes longer to reach
  // Over a region holding both, the planner goes up the slope.
  Points2 both(4, 2);
  both << -0.005, 0.008, 0.025, 0.008, 0.025, 0.016, -0.005, 0.016;
  const NextTouch n = plan_next_touch(*f, ExploreRegion(std::move(both), 0.001), s, o);
  ASSERT_TRUE(n.best);
  EXPECT_GT(n.best->contacts.points(0, 0), 0.010);
  EXPECT_LT(n.best->contacts.normals(0, 2), 0.99);
}

TEST(NextTouch, OffTheTissueNothingIsCandidateAndTheRegionIsExhausted) {
  const Points curve = testing::line_mm(kFlat, -20, 20, 0, 41);
  const auto f = testing::fixture_on(kFlat, curve, Eigen::VectorXd::Constant(41, 2.0));
  Points2 off(4, 2);  // 40 to 60 mm in x: the tissue ends at 30
  off << 0.04, -0.01, 0.06, -0.01, 0.06, 0.01, 0.04, 0.01;
  TouchState s;
  const NextTouch n = plan_next_touch(*f, ExploreRegion(off, 0.002), s);
  EXPECT_FALSE(n.best);
  EXPECT_EQ(n.candidates, 0);
  EXPECT_EQ(n.max_gain_m2, 0.0);
  EXPECT_EQ(ExploreStop().decide(5.0, f->curve_error_m, n.max_gain_m2).reason,
            ExploreStopReason::region_exhausted);
  // And every sample at the floor: candidates, but none gains.
  const auto good = testing::fixture_on(kFlat, curve, Eigen::VectorXd::Constant(41, 0.1));
  const NextTouch m = plan_next_touch(*good, ExploreRegion(testing::square_m(0.02), 0.002), s);
  EXPECT_GT(m.candidates, 0);
  EXPECT_EQ(m.max_gain_m2, 0.0);
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NextTouch, RefusesBadInput) {
  const Points curve = testing::line_mm(kFlat, -20, 20, 0, 5);
  const Eigen::VectorXd err = Eigen::VectorXd::Constant(5, 1.0e-3);
  const geometry::MeshClosestPoint surface([] {
    geometry::TriangleMesh m = testing::tissue_mm(kFlat, 6);
    m.vertices *= 1e-3;
    return m;
  }());
  const ExploreRegion region(testing::square_m(0.02), 0.002);
  auto plan = [&](const Points& c, const Eigen::VectorXd& e, const TouchState& s = {},
                  const NextTouchOptions& o = {}) {
    return message_of([&] { plan_next_touch(FixtureGeometry{1, surface, c, e}, region, s, o); });
  };
  EXPECT_NE(plan(Points(0, 3), Eigen::VectorXd()).find("no curve"), std::string::npos);
  EXPECT_NE(plan(curve * 1e-3, Eigen::VectorXd()).find("carries no confidence"), std::string::npos);
  EXPECT_NE(plan(curve * 1e-3, Eigen::VectorXd::Constant(4, 1e-3)).find("4 values for 5"),
            std::string::npos);
  Eigen::VectorXd nan = err;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(plan(curve * 1e-3, nan).find("value 2 is not a finite error"), std::string::npos);
  Points bad_curve = curve * 1e-3;
  bad_curve(3, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(plan(bad_curve, err).find("curve"), std::string::npos);
  TouchState s;
  s.probe_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(plan(curve * 1e-3, err, s).find("probe"), std::string::npos);
  s = {}, s.contacts.points = curve * 1e-3;
  EXPECT_NE(plan(curve * 1e-3, err, s).find("without normals"), std::string::npos);
  NextTouchOptions o;
  o.scan_speed_m_s = 0.0;
  EXPECT_NE(plan(curve * 1e-3, err, {}, o).find("speeds"), std::string::npos);
  o = {}, o.overhead_s = 0.0;
  EXPECT_NE(plan(curve * 1e-3, err, {}, o).find("overhead_s"), std::string::npos);
  // The region: under 3 points, a margin that swallows it.
  EXPECT_NE(
      message_of([] { ExploreRegion(testing::square_m(0.02).topRows(2), 0.0); }).find("at least 3"),
      std::string::npos);
  EXPECT_NE(
      message_of([] { ExploreRegion(testing::square_m(0.02), 0.025); }).find("swallows the region"),
      std::string::npos);
  EXPECT_EQ(plan(curve * 1e-3, err), "");
}

}  // namespace
}  // namespace vfreg::robot
