// The predicted gain of new contacts (touch_gain.hpp): the local term's known answer and its
// saturation at the floor; the pose term: on a flat patch of contacts (a free in-plane slide),
// contacts on a slope or a rim gain more than as many on the flat; the gain never exceeds what
// the samples have to give; bad input.

#include "vfreg/robot/planning/touch_gain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "explore_fixture.hpp"
#include "vfreg/robot/planning/surface_below.hpp"

namespace vfreg::robot {
namespace {

using geometry::Points;
using geometry::PointSet;
using geometry::Vec3;

PointSet one(const Vec3& p, const Vec3& n = Vec3::UnitZ()) {
  PointSet s;
  s.points = p.transpose(), s.normals = n.transpose();
  return s;
}

TEST(TouchGain, TheLocalTermFallsOffWithDistanceAndSamplesAtTheFloorGainNothing) {
  Points curve(3, 3);
  curve << 0, 0, 0, 0.05, 0, 0, 0.10, 0, 0;
  Eigen::VectorXd err(3);
  err << 1e-3, 5e-5, 1e-3;  // the middle sample is under the floor (0.1 mm)
  const TouchGainOptions o;
  const TouchGainModel model(curve, err, PointSet{}, o);
  EXPECT_NEAR(model.reducible_m2(), 2 * (1e-6 - 1e-8), 1e-18);
  const double r = o.influence_radius_m;
  // One radius from the first sample: exp(−½) of its reducible error; the rest is too far.
  const TouchGain g = model.predict(one(Vec3(0, r, 0)));
  EXPECT_NEAR(g.local_m2, (1e-6 - 1e-8) * std::exp(-0.5), 1e-15);
  EXPECT_EQ(g.pose_m2, 0.0);  // no contacts yet: no pose term
  // On the middle sample: nothing there to gain, its neighbours are 50 mm off.
  EXPECT_LT(model.predict(one(Vec3(0.05, 0, 0))).total_m2(), 1e-20);
}

// A flat 20 × 20 mm patch at 2 mm spacing, normals up: it cannot see an in-plane slide.
PointSet flat_patch() {
  PointSet s;
  s.points.resize(121, 3), s.normals.resize(121, 3);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      s.points.row(i * 11 + j) << -0.02 + 0.002 * i, -0.01 + 0.002 * j, 0.0,
          s.normals.row(i * 11 + j) << 0, 0, 1;
  return s;
}

TEST(TouchGain, OnAFlatPatchASlopeOrARimPinsThePoseAndTheFlatDoesNot) {
  // The tissue: flat for x < 10 mm, a 30° slope beyond (a rim). The curve runs over both.
  const double t = std::tan(std::numbers::pi / 6);
  const testing::Height h = [t](double x, double) { return x > 10.0 ? t * (x - 10.0) : 0.0; };
  geometry::TriangleMesh m = testing::tissue_mm(h);
  m.vertices *= 1e-3;
  const geometry::MeshClosestPoint surface(std::move(m));
  const Points curve = testing::line_mm(h, -25, 25, 0.0, 51) * 1e-3;
  const Eigen::VectorXd err = Eigen::VectorXd::Constant(51, 2e-3);
  const TouchGainModel model(curve, err, flat_patch());
  // Ten contacts across y (far from the curve: no local gain) on the flat and on the slope.
  auto strip = [&](double x) {
    PointSet s;
    s.points.resize(10, 3), s.normals.resize(10, 3);
    for (int k = 0; k < 10; ++k) {
      const auto p = surface_below(surface, Eigen::Vector2d(x, 0.012 + 0.001 * k), 1.0);
      EXPECT_TRUE(p);
      s.points.row(k) = p->point.transpose(), s.normals.row(k) = p->normal.transpose();
    }
    return s;
  };
  const TouchGain on_flat = model.predict(strip(0.0)), on_slope = model.predict(strip(0.02));
  EXPECT_LT(on_flat.local_m2, 1e-3 * model.reducible_m2());
  EXPECT_LT(on_slope.local_m2, 1e-3 * model.reducible_m2());
  EXPECT_GT(on_slope.pose_m2, 10.0 * on_flat.pose_m2);
  EXPECT_GT(on_slope.pose_m2, 0.05 * model.reducible_m2());
  EXPECT_LE(on_slope.total_m2(), model.reducible_m2());
  // A contact tilted by hand on the flat (a rim's normal) does the same as the slope's.
  PointSet rim = strip(0.0);
  rim.normals.rowwise() = Vec3(-0.5, 0, std::sqrt(0.75)).transpose();
  EXPECT_GT(model.predict(rim).pose_m2, 10.0 * on_flat.pose_m2);
}

TEST(TouchGain, NeverMoreThanTheSamplesHaveToGive) {
  Points curve = testing::line_mm([](double, double) { return 0.0; }, -10, 10, 0, 21) * 1e-3;
  Eigen::VectorXd err = Eigen::VectorXd::LinSpaced(21, 1e-4, 3e-3);
  PointSet patch = flat_patch();
  const TouchGainModel model(curve, err, patch);
  PointSet dense;  // on every sample, tilted: the most a touch could do
  dense.points = curve, dense.normals = Points(21, 3);
  dense.normals.rowwise() = Vec3(0.6, 0, 0.8).transpose();
  const TouchGain g = model.predict(dense);
  EXPECT_LE(g.total_m2(), model.reducible_m2() * (1 + 1e-12));
  EXPECT_GT(g.local_m2, 0.99 * model.reducible_m2());
}

std::string message_of(const Points& c, const Eigen::VectorXd& e, const PointSet& k,
                       const TouchGainOptions& o = {}) {
  try {
    TouchGainModel m(c, e, k, o);
  } catch (const std::invalid_argument& ex) {
    return ex.what();
  }
  return "";
}

TEST(TouchGain, RefusesBadInput) {
  Points c(2, 3);
  c << 0, 0, 0, 0.01, 0, 0;
  const Eigen::VectorXd e = Eigen::VectorXd::Constant(2, 1e-3);
  EXPECT_NE(message_of(Points(0, 3), Eigen::VectorXd(), {}).find("no curve"), std::string::npos);
  EXPECT_NE(message_of(c, Eigen::VectorXd(), {}).find("carries no confidence"), std::string::npos);
  EXPECT_NE(message_of(c, Eigen::VectorXd::Constant(3, 1e-3), {}).find("3 values for 2"),
            std::string::npos);
  Eigen::VectorXd nan = e;
  nan[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message_of(c, nan, {}).find("value 1 is not a finite error"), std::string::npos);
  Points cn = c;
  cn(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(cn, e, {}).find("curve"), std::string::npos);
  PointSet no_normals;
  no_normals.points = c;
  EXPECT_NE(message_of(c, e, no_normals).find("without normals"), std::string::npos);
  TouchGainOptions bad;
  bad.influence_radius_m = 0.0;
  EXPECT_NE(message_of(c, e, {}, bad).find("influence_radius_m"), std::string::npos);
  bad = {}, bad.pose_weight = 1.5;
  EXPECT_NE(message_of(c, e, {}, bad).find("pose_weight"), std::string::npos);
}

}  // namespace
}  // namespace vfreg::robot
