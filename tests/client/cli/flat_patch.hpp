#pragma once
// The fit check's textbook suspect for the CLI tests: a flat plane model (the height field's
// 80 × 60 mm, a straight VF curve on it) and a flat 30 × 30 mm square patch of it scanned, with
// normals. Any slide of the model in the plane fits the patch, so the data single out no answer.

#include <filesystem>

#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/primitives.hpp"

namespace vfreg::testing {

// Writes plane.stl, plane_curve.csv and patch.ply into `dir`.
inline void write_flat_patch_files(const std::filesystem::path& dir) {
  namespace g = vfreg::geometry;
  g::write_mesh(dir / "plane.stl", g::make_height_field([](double, double) { return 0.0; }));
  g::Points line(41, 3);
  for (int i = 0; i < 41; ++i) line.row(i) << -30.0 + 1.5 * i, 5.0, 0.0;
  g::write_curve(dir / "plane_curve.csv", line);
  g::PointSet patch{g::Points(21 * 21, 3), g::Points(21 * 21, 3)};
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      patch.points.row(21 * i + j) << -10.0 + 1.5 * i, -12.0 + 1.5 * j, 0.0;
      patch.normals.row(21 * i + j) << 0.0, 0.0, 1.0;
    }
  g::write_point_set(dir / "patch.ply", patch);
}

}  // namespace vfreg::testing
