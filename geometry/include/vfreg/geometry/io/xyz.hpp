#pragma once
// Point text files (.xyz, .csv, .txt): one point per line, `x y z` or `x y z nx ny nz`, separated
// by commas and/or whitespace; `#` starts a comment; a first line without numbers is a header.

#include <filesystem>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

// Throws FormatError (the line and what was expected) for bad numbers, NaN/Inf, a column count
// other than 3 or 6, or rows that change column count.
PointSet read_xyz(const std::filesystem::path& path);

enum class TextDelimiter { space, comma };
// CSV files get a header line `x,y,z[,nx,ny,nz]`.
void write_xyz(const std::filesystem::path& path, const PointSet& set,
               TextDelimiter delimiter = TextDelimiter::space);

}  // namespace vfreg::geometry
