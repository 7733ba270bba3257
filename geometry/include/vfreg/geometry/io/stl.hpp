#pragma once
// STL, ASCII and binary. Reading welds bit-identical corners into shared vertices.

#include <filesystem>

#include "vfreg/geometry/io/encoding.hpp"
#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

// Detects binary (84 + 50·count bytes) or ASCII ("solid ..."). Throws FormatError.
TriangleMesh read_stl(const std::filesystem::path& path);
void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh,
               Encoding encoding = Encoding::binary_little_endian);

}  // namespace vfreg::geometry
