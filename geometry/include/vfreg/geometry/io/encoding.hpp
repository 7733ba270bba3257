#pragma once

namespace vfreg::geometry {

// How a writer encodes its file. STL's binary form is little-endian only.
enum class Encoding { ascii, binary_little_endian, binary_big_endian };

}  // namespace vfreg::geometry
