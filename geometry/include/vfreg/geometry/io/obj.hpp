#pragma once
// Wavefront OBJ: `v` and `f` (v, v/vt, v/vt/vn, v//vn; negative indices count back; polygons are
// fan-triangulated). `vn` is kept as vertex normals when there is one per vertex. Everything else
// (vt, g, o, s, usemtl, mtllib, l) is ignored.

#include <filesystem>

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

// Vertices and faces (possibly none: a point cloud). Throws FormatError.
TriangleMesh read_obj(const std::filesystem::path& path);
void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace vfreg::geometry
