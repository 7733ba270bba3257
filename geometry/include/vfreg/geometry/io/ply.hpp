#pragma once
// PLY: ASCII and binary (little and big endian). Reads `vertex` (x, y, z, optional nx, ny, nz) and
// `face` (vertex_indices or vertex_index lists; polygons are fan-triangulated); other elements and
// properties are skipped.

#include <filesystem>

#include "vfreg/geometry/io/encoding.hpp"
#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

// Vertices, faces (possibly none: a point cloud) and vertex normals when the file has them.
// Throws FormatError.
TriangleMesh read_ply(const std::filesystem::path& path);

// Writes vertices (with vertex_normals when present) and faces (when present).
void write_ply(const std::filesystem::path& path, const TriangleMesh& mesh,
               Encoding encoding = Encoding::binary_little_endian);

}  // namespace vfreg::geometry
