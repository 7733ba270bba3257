#pragma once
// Analytic meshes with known answers, for tests, benchmarks and the phantom.

#include <functional>

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

// Axis-aligned box centred at the origin: 8 vertices, 12 outward faces. Normals computed.
TriangleMesh make_box(const Vec3& size);

// Icosphere centred at the origin: 12 vertices refined `subdivisions` times (each ×4 faces),
// vertices exactly on the sphere. Normals computed.
TriangleMesh make_icosphere(double radius, int subdivisions);

struct HeightFieldOptions {
  double size_x = 80.0;  // extent along x (mesh units, mm for phantoms)
  double size_y = 60.0;  // extent along y
  int cells_x = 80;      // grid cells along x
  int cells_y = 60;      // grid cells along y
};
// Open surface z = height(x, y) over [-size_x/2, size_x/2] × [-size_y/2, size_y/2], normals up
// (+z).
TriangleMesh make_height_field(const std::function<double(double, double)>& height,
                               const HeightFieldOptions& options = {});

}  // namespace vfreg::geometry
