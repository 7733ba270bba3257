// The tissue below a point of the XY plane (surface_below.hpp): known answers on a raised plane,
// a 30° slope and a bump; none off the footprint or on a slope steeper than the probe follows.

#include "vfreg/robot/planning/surface_below.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "explore_fixture.hpp"

namespace vfreg::robot {
namespace {

using V2 = Eigen::Vector2d;

geometry::MeshClosestPoint surface_m(const testing::Height& h, int cells = 60) {
  geometry::TriangleMesh m = testing::tissue_mm(h, cells);
  m.vertices *= 1e-3;
  return geometry::MeshClosestPoint(std::move(m));
}

TEST(SurfaceBelow, ARaisedPlaneAndA30DegreeSlope) {
  const auto plane = surface_m([](double, double) { return 5.0; });
  const auto p = surface_below(plane, V2(0.0123, -0.004), 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR((p->point - geometry::Vec3(0.0123, -0.004, 0.005)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p->normal - geometry::Vec3::UnitZ()).norm(), 0.0, 1e-9);
  const double t = std::tan(std::numbers::pi / 6);
  const auto slope = surface_m([t](double x, double) { return t * x; }, 6);
  const auto s = surface_below(slope, V2(0.011, 0.007), 0.05);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->point.z(), t * 0.011, 1e-9);
  EXPECT_NEAR(s->point.head<2>().x(), 0.011, 1e-6);
  EXPECT_NEAR(s->normal.dot(geometry::Vec3(-std::sin(std::numbers::pi / 6), 0,
                                           std::cos(std::numbers::pi / 6))),
              1.0, 1e-9);
}

TEST(SurfaceBelow, ABumpIsMetUnderTheQueryNotAtItsClosestPointFromAbove) {
  const auto h = [](double x, double y) { return 8.0 * std::exp(-(x * x + y * y) / 100.0); };
  const auto bump = surface_m(h);
  for (const V2& xy : {V2(0.004, 0.0), V2(-0.007, 0.005), V2(0.015, -0.012)}) {
    const auto p = surface_below(bump, xy, 0.05);
    ASSERT_TRUE(p);
    EXPECT_NEAR((p->point.head<2>() - xy).norm(), 0.0, 1e-6);
    EXPECT_NEAR(p->point.z(), h(xy.x() * 1e3, xy.y() * 1e3) * 1e-3, 2e-4);  // the mesh's facets
    EXPECT_GT(p->normal.z(), 0.0);
  }
}

TEST(SurfaceBelow, NoneOffTheFootprintOrOnASlopeTooSteep) {
  const auto plane = surface_m([](double, double) { return 0.0; });
  EXPECT_FALSE(surface_below(plane, V2(0.031, 0.0), 0.05));
  EXPECT_FALSE(surface_below(plane, V2(0.05, 0.05), 0.05));
  const double t = std::tan(70.0 * std::numbers::pi / 180.0);
  const auto steep = surface_m([t](double x, double) { return t * x; }, 6);
  EXPECT_FALSE(surface_below(steep, V2(0.0, 0.0), 0.5));
  SurfaceBelowOptions o;
  o.max_slope_deg = 75.0;
  EXPECT_TRUE(surface_below(steep, V2(0.0, 0.0), 0.5, o));
}

}  // namespace
}  // namespace vfreg::robot
