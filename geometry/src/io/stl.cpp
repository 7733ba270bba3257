#include "vfreg/geometry/io/stl.hpp"

#include <cstring>
#include <stdexcept>

#include "parse_support.hpp"

namespace vfreg::geometry {
namespace {

using io_detail::Bytes;
using io_detail::Lines;
using io_detail::VertexWelder;

constexpr size_t kHeader = 84, kRecord = 50;

TriangleMesh finish(VertexWelder& welder, std::vector<Eigen::Vector3i>& faces) {
  TriangleMesh mesh;
  mesh.vertices = io_detail::to_points(welder.vertices);
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    mesh.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  compute_normals(mesh);
  return mesh;
}

TriangleMesh read_binary(const std::string& file, std::string_view data) {
  if (data.size() < kHeader) {
    throw FormatError(file, "byte 0",
                      "binary STL needs an 84-byte header, the file has " +
                          std::to_string(data.size()) + " bytes");
  }
  Bytes bytes(file, data, 80);
  const auto count = bytes.read<std::uint32_t>(std::endian::little, "the triangle count");
  if (count > bytes.remaining() / kRecord) {
    throw FormatError(file, "byte 80",
                      "binary STL declares " + std::to_string(count) + " triangles (" +
                          std::to_string(kHeader + count * kRecord) + " bytes) but the file has " +
                          std::to_string(data.size()) + " bytes");
  }
  if (count == 0) throw FormatError(file, "byte 80", "binary STL declares no triangles");
  VertexWelder welder;
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    for (int k = 0; k < 3; ++k) bytes.read<float>(std::endian::little, "a facet normal");
    Eigen::Vector3i face;
    for (int k = 0; k < 3; ++k) {
      const size_t at = bytes.offset();
      Vec3 v;
      for (int d = 0; d < 3; ++d) v[d] = bytes.read<float>(std::endian::little, "a vertex");
      if (!v.allFinite()) {
        throw FormatError(file, "byte " + std::to_string(at),
                          "triangle " + std::to_string(t) + " has a NaN or infinite vertex");
      }
      face[k] = welder.index_of(v);
    }
    bytes.read<std::uint16_t>(std::endian::little, "an attribute count");
    faces.push_back(face);
  }
  return finish(welder, faces);
}

TriangleMesh read_ascii(const std::string& file, std::string_view text) {
  Lines lines(file, text);
  std::string_view line;
  auto next_tokens = [&](std::string_view expected) {
    while (lines.next(line)) {
      auto tokens = io_detail::split(line);
      if (!tokens.empty()) return tokens;
    }
    throw FormatError(file, "line " + std::to_string(lines.number()),
                      "file ends where '" + std::string(expected) + "' was expected");
  };
  auto expect = [&](const std::vector<std::string_view>& tokens, std::string_view word,
                    size_t count) {
    if (tokens[0] != word || tokens.size() != count) {
      lines.fail("expected '" + std::string(word) + "' with " + std::to_string(count - 1) +
                 " values, found '" + std::string(io_detail::trim(line)) + "'");
    }
  };
  auto first = next_tokens("solid");
  if (first[0] != "solid") lines.fail("an ASCII STL starts with 'solid'");
  VertexWelder welder;
  std::vector<Eigen::Vector3i> faces;
  for (;;) {
    auto tokens = next_tokens("facet or endsolid");
    if (tokens[0] == "endsolid") break;
    if (tokens[0] != "facet" || tokens.size() != 5 || tokens[1] != "normal") {
      lines.fail("expected 'facet normal nx ny nz' or 'endsolid', found '" +
                 std::string(io_detail::trim(line)) + "'");
    }
    expect(next_tokens("outer loop"), "outer", 2);
    Eigen::Vector3i face;
    for (int k = 0; k < 3; ++k) {
      auto v = next_tokens("vertex");
      expect(v, "vertex", 4);
      face[k] =
          welder.index_of({lines.number_at(v[1], "vertex x"), lines.number_at(v[2], "vertex y"),
                           lines.number_at(v[3], "vertex z")});
    }
    expect(next_tokens("endloop"), "endloop", 1);
    expect(next_tokens("endfacet"), "endfacet", 1);
    faces.push_back(face);
  }
  if (faces.empty()) lines.fail("ASCII STL has no facets");
  return finish(welder, faces);
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = io_detail::read_file(path);
  if (data.size() >= kHeader) {
    std::uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
    if (kHeader + static_cast<std::uint64_t>(count) * kRecord == data.size())
      return read_binary(file, data);
  }
  const std::string_view head = std::string_view(data).substr(0, 100);
  if (io_detail::trim(head).starts_with("solid") && head.find('\0') == std::string_view::npos) {
    return read_ascii(file, data);
  }
  return read_binary(file, data);
}

void write_stl(const std::filesystem::path& path, const TriangleMesh& input, Encoding encoding) {
  require_valid(input, path.string());
  if (encoding == Encoding::binary_big_endian) {
    throw std::invalid_argument(path.string() + ": STL has no big-endian form");
  }
  TriangleMesh mesh = input;
  if (mesh.face_normals.rows() != mesh.face_count()) compute_normals(mesh);
  std::string out;
  if (encoding == Encoding::ascii) {
    out = "solid vfreg\n";
    for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
      out += "facet normal";
      for (int d = 0; d < 3; ++d)
        out += ' ', io_detail::append_number(out, mesh.face_normals(f, d));
      out += "\n outer loop\n";
      for (int k = 0; k < 3; ++k) {
        out += "  vertex";
        for (int d = 0; d < 3; ++d) out += ' ', io_detail::append_number(out, mesh.corner(f, k)[d]);
        out += '\n';
      }
      out += " endloop\nendfacet\n";
    }
    out += "endsolid vfreg\n";
  } else {
    out.assign(80, '\0');
    out.replace(0, 24, "vfreg binary STL (float)");
    io_detail::append_binary(out, static_cast<std::uint32_t>(mesh.face_count()),
                             std::endian::little);
    for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
      for (int d = 0; d < 3; ++d) {
        io_detail::append_binary(out, static_cast<float>(mesh.face_normals(f, d)),
                                 std::endian::little);
      }
      for (int k = 0; k < 3; ++k) {
        for (int d = 0; d < 3; ++d) {
          io_detail::append_binary(out, static_cast<float>(mesh.corner(f, k)[d]),
                                   std::endian::little);
        }
      }
      io_detail::append_binary(out, std::uint16_t{0}, std::endian::little);
    }
  }
  io_detail::write_file(path, out);
}

}  // namespace vfreg::geometry
