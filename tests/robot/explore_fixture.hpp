#pragma once
// Fixtures for the adaptive exploration's tests: a height-field tissue z = height(x, y) (mm) of
// 60 × 60 mm with a VF curve on it and its per-sample confidence (mm), in the task frame (m) by
// an identity placement; square regions and straight curves.

#include <functional>

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/model/fixture_geometry.hpp"
#include "vfreg/robot/planning/raster.hpp"

namespace vfreg::robot::testing {

using Height = std::function<double(double, double)>;  // mm → mm

inline geometry::TriangleMesh tissue_mm(const Height& height, int cells = 60) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 60.0;
  o.cells_x = o.cells_y = cells;
  return geometry::make_height_field(height, o);
}

// n samples from (x0, y) to (x1, y) on the surface, mm.
inline geometry::Points line_mm(const Height& height, double x0, double x1, double y, int n) {
  geometry::Points c(n, 3);
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * i / (n - 1);
    c.row(i) << x, y, height(x, y);
  }
  return c;
}

inline std::shared_ptr<const FixtureGeometry> fixture_on(const Height& height,
                                                         const geometry::Points& curve_mm,
                                                         const Eigen::VectorXd& error_mm) {
  return FixtureGeometry::build(1, tissue_mm(height), curve_mm, error_mm, Placement{});
}

// The square [-h, h]² (m), counter-clockwise.
inline Points2 square_m(double h) {
  Points2 p(4, 2);
  p << -h, -h, h, -h, h, h, -h, h;
  return p;
}

}  // namespace vfreg::robot::testing
