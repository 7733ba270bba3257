#pragma once
// A fixture snapshot for the robot tests: a flat 60 × 60 mm surface at height z_mm and a straight
// 40 mm VF curve on it along x, with an optional per-sample error (mm).

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/model/fixture_geometry.hpp"

namespace vfreg::robot::testing {

inline std::shared_ptr<const FixtureGeometry> flat_fixture(int version, double z_mm,
                                                           const Eigen::VectorXd& error_mm = {}) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 60.0;
  o.cells_x = o.cells_y = 6;
  geometry::TriangleMesh m = geometry::make_height_field([](double, double) { return 0.0; }, o);
  geometry::Points curve(2, 3);
  curve << -20, 0, 0, 20, 0, 0;
  Placement p;
  p.t = Eigen::Vector3d(0, 0, z_mm * 1e-3);
  return FixtureGeometry::build(version, m, curve, error_mm, p);
}

}  // namespace vfreg::robot::testing
