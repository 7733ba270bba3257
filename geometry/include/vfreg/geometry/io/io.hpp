#pragma once
// Reading and writing by file extension: .stl .ply .obj (meshes; their vertices as points),
// .xyz .txt .csv (points), .mrk.json (Slicer curves, LPS).

#include <filesystem>

#include "vfreg/geometry/io/encoding.hpp"
#include "vfreg/geometry/io/format_error.hpp"
#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

enum class FileFormat { stl, ply, obj, xyz, csv, markups };

// Throws FormatError naming the file for an extension vfreg does not know.
FileFormat format_of(const std::filesystem::path& path);

struct WriteOptions {
  Encoding encoding = Encoding::binary_little_endian;  // for STL and PLY
};

// A mesh with faces (STL, PLY, OBJ). FormatError otherwise, or for a file without faces.
TriangleMesh read_mesh(const std::filesystem::path& path);
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                const WriteOptions& options = {});

// Points from any format (a mesh's vertices; a curve's control points), with normals where the file
// has them.
PointSet read_point_set(const std::filesystem::path& path);
void write_point_set(const std::filesystem::path& path, const PointSet& set,
                     const WriteOptions& options = {});

// An ordered curve: control points of a .mrk.json (LPS), or the rows of a point file in order.
Points read_curve(const std::filesystem::path& path);
void write_curve(const std::filesystem::path& path, const Points& curve,
                 const WriteOptions& options = {});

}  // namespace vfreg::geometry
