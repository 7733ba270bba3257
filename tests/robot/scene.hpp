#pragma once
// Shared set-ups of the robot tests: a tilted plane (metres) placed anywhere.

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot::testing {

// A flat square of `size` m through `center` with unit normal `normal` (an open surface, normal
// on its upper side).
inline geometry::TriangleMesh plane_through(const Vec3& center, const Vec3& normal,
                                            double size = 0.12) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = size;
  o.cells_x = o.cells_y = 12;
  geometry::TriangleMesh m = geometry::make_height_field([](double, double) { return 0.0; }, o);
  const Mat3 R =
      Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), normal.normalized()).toRotationMatrix();
  m.vertices = (m.vertices * R.transpose()).rowwise() + center.transpose();
  geometry::compute_normals(m);
  return m;
}

}  // namespace vfreg::robot::testing
