#include "vfreg/geometry/io/ply.hpp"

#include <limits>
#include <optional>
#include <stdexcept>

#include "parse_support.hpp"

namespace vfreg::geometry {
namespace {

using io_detail::Bytes;
using io_detail::Lines;

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  size_t body_offset = 0;
  size_t body_line = 0;  // number of the last header line (ASCII bodies count on from it)
};

size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 0;
}

std::optional<Type> type_named(std::string_view s) {
  if (s == "char" || s == "int8") return Type::i8;
  if (s == "uchar" || s == "uint8") return Type::u8;
  if (s == "short" || s == "int16") return Type::i16;
  if (s == "ushort" || s == "uint16") return Type::u16;
  if (s == "int" || s == "int32") return Type::i32;
  if (s == "uint" || s == "uint32") return Type::u32;
  if (s == "float" || s == "float32") return Type::f32;
  if (s == "double" || s == "float64") return Type::f64;
  return std::nullopt;
}

Header read_header(const std::string& file, std::string_view data) {
  Lines lines(file, data);
  std::string_view line;
  if (!lines.next(line) || io_detail::trim(line) != "ply")
    lines.fail("a PLY file starts with 'ply'");
  Header h;
  bool have_format = false;
  for (;;) {
    if (!lines.next(line)) lines.fail("the header ends without 'end_header'");
    const auto t = io_detail::split(line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    auto type_at = [&](std::string_view s) {
      const auto ty = type_named(s);
      if (!ty) lines.fail("unknown property type '" + std::string(s) + "'");
      return *ty;
    };
    if (t[0] == "format") {
      if (t.size() != 3) lines.fail("expected 'format <encoding> 1.0'");
      if (t[1] == "ascii")
        h.encoding = Encoding::ascii;
      else if (t[1] == "binary_little_endian")
        h.encoding = Encoding::binary_little_endian;
      else if (t[1] == "binary_big_endian")
        h.encoding = Encoding::binary_big_endian;
      else
        lines.fail("unknown PLY format '" + std::string(t[1]) + "'");
      have_format = true;
    } else if (t[0] == "element") {
      if (t.size() != 3) lines.fail("expected 'element <name> <count>'");
      const long long n = lines.integer_at(t[2], "the element count");
      if (n < 0) lines.fail("negative element count");
      h.elements.push_back({std::string(t[1]), static_cast<std::uint64_t>(n), {}});
    } else if (t[0] == "property") {
      if (h.elements.empty()) lines.fail("'property' before any 'element'");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        p.list = true, p.count_type = type_at(t[2]), p.type = type_at(t[3]), p.name = t[4];
        if (p.count_type == Type::f32 || p.count_type == Type::f64)
          lines.fail("list counts must be integers");
      } else if (t.size() == 3) {
        p.type = type_at(t[1]), p.name = t[2];
      } else {
        lines.fail("expected 'property <type> <name>' or 'property list <count> <type> <name>'");
      }
      h.elements.back().properties.push_back(p);
    } else if (t[0] == "end_header") {
      break;
    } else {
      lines.fail("unexpected header line '" + std::string(io_detail::trim(line)) + "'");
    }
  }
  if (!have_format) lines.fail("the header has no 'format' line");
  h.body_offset = lines.offset();
  h.body_line = lines.number();
  return h;
}

// Reads one value as double from a binary or ASCII body.
class Body {
 public:
  Body(const std::string& file, std::string_view data, const Header& h)
      : order_(h.encoding == Encoding::binary_big_endian ? std::endian::big : std::endian::little),
        ascii_(h.encoding == Encoding::ascii),
        bytes_(file, data, std::min(h.body_offset, data.size())),
        lines_(file, data.substr(std::min(h.body_offset, data.size()))),
        line_base_(h.body_line) {}

  // Fails unless `count` elements of at least `min_bytes` each can still be in the file.
  void require_room(const Element& e) {
    if (e.properties.empty() && e.count > 0) fail("element '" + e.name + "' has no properties");
    size_t min_bytes = 0;
    for (const auto& p : e.properties)
      min_bytes += ascii_ ? 0 : size_of(p.list ? p.count_type : p.type);
    if (ascii_) min_bytes = 2;  // at least one character and a line end
    const size_t left = ascii_ ? bytes_.remaining() - std::min(lines_.offset(), bytes_.remaining())
                               : bytes_.remaining();
    if (min_bytes > 0 && e.count > left / min_bytes) {
      fail("the header declares " + std::to_string(e.count) + " '" + e.name +
           "' elements (at least " + std::to_string(min_bytes) + " bytes each) but only " +
           std::to_string(left) + " bytes remain");
    }
  }

  void begin_element(std::string_view what) {
    if (!ascii_) return;
    std::string_view line;
    do {
      if (!lines_.next(line)) fail("file ends before all " + std::string(what) + " elements");
      tokens_ = io_detail::split(line);
    } while (tokens_.empty());
    next_token_ = 0;
  }
  void end_element() {
    if (ascii_ && next_token_ != tokens_.size())
      fail("more values on the line than the header declares");
  }

  double value(Type t, std::string_view what) {
    if (ascii_) {
      if (next_token_ >= tokens_.size())
        fail("too few values on the line for " + std::string(what));
      return number(tokens_[next_token_++], t, what);
    }
    switch (t) {
      case Type::i8:
        return bytes_.read<std::int8_t>(order_, what);
      case Type::u8:
        return bytes_.read<std::uint8_t>(order_, what);
      case Type::i16:
        return bytes_.read<std::int16_t>(order_, what);
      case Type::u16:
        return bytes_.read<std::uint16_t>(order_, what);
      case Type::i32:
        return bytes_.read<std::int32_t>(order_, what);
      case Type::u32:
        return bytes_.read<std::uint32_t>(order_, what);
      case Type::f32:
        return bytes_.read<float>(order_, what);
      case Type::f64:
        return bytes_.read<double>(order_, what);
    }
    return 0.0;
  }

  [[noreturn]] void fail(const std::string& what) const {
    if (ascii_) {
      throw FormatError(lines_.file(), "line " + std::to_string(line_base_ + lines_.number()),
                        what);
    }
    bytes_.fail(what);
  }
  std::string location() const {
    return ascii_ ? "line " + std::to_string(line_base_ + lines_.number())
                  : "byte " + std::to_string(bytes_.offset());
  }

 private:
  double number(std::string_view token, Type t, std::string_view what) const {
    if (t == Type::f32 || t == Type::f64) {
      try {
        return lines_.number_at(token, what);
      } catch (const FormatError&) {
        fail("expected a finite number for " + std::string(what) + ", found '" +
             std::string(token) + "'");
      }
    }
    try {
      return static_cast<double>(lines_.integer_at(token, what));
    } catch (const FormatError&) {
      fail("expected an integer for " + std::string(what) + ", found '" + std::string(token) + "'");
    }
  }

  std::endian order_;
  bool ascii_;
  Bytes bytes_;
  Lines lines_;
  size_t line_base_;
  std::vector<std::string_view> tokens_;
  size_t next_token_ = 0;
};

int index_of(const Element& e, std::string_view name) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].name == name && !e.properties[i].list) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

TriangleMesh read_ply(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = io_detail::read_file(path);
  const Header h = read_header(file, data);
  Body body(file, data, h);

  TriangleMesh mesh;
  bool have_vertices = false, have_normals = false;
  std::vector<Eigen::Vector3i> faces;
  for (const Element& e : h.elements) {
    body.require_room(e);
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, face_list = -1;
    if (is_vertex) {
      if (e.count > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max())) {
        body.fail("too many vertices: " + std::to_string(e.count));
      }
      const char* names[3] = {"x", "y", "z"};
      const char* nnames[3] = {"nx", "ny", "nz"};
      for (int d = 0; d < 3; ++d) xyz[d] = index_of(e, names[d]), nxyz[d] = index_of(e, nnames[d]);
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
        body.fail("the vertex element has no x, y, z properties");
      have_normals = nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
      have_vertices = true;
      mesh.vertices.resize(static_cast<Eigen::Index>(e.count), 3);
      if (have_normals) mesh.vertex_normals.resize(static_cast<Eigen::Index>(e.count), 3);
    }
    if (is_face) {
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const auto& p = e.properties[i];
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
          face_list = static_cast<int>(i);
      }
      if (face_list < 0) body.fail("the face element has no vertex_indices list");
      faces.reserve(static_cast<size_t>(e.count));
    }
    for (std::uint64_t row = 0; row < e.count; ++row) {
      body.begin_element(e.name);
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (p.list) {
          const double count = body.value(p.count_type, "a list count");
          if (count < 0) body.fail("negative list length");
          const auto len = static_cast<std::uint64_t>(count);
          if (static_cast<int>(pi) != face_list) {
            for (std::uint64_t k = 0; k < len; ++k) body.value(p.type, p.name);
            continue;
          }
          if (len < 3)
            body.fail("face " + std::to_string(row) + " has " + std::to_string(len) + " corners");
          std::int64_t first = 0, prev = 0;
          for (std::uint64_t k = 0; k < len; ++k) {
            const double raw = body.value(p.type, "a face index");
            const auto idx = static_cast<std::int64_t>(raw);
            if (raw != static_cast<double>(idx) || idx < 0 ||
                (have_vertices && idx >= mesh.vertices.rows()) ||
                idx > std::numeric_limits<std::int32_t>::max()) {
              body.fail(
                  "face " + std::to_string(row) + " refers to vertex " +
                  (raw == static_cast<double>(idx) ? std::to_string(idx) : std::to_string(raw)) +
                  (have_vertices ? " of " + std::to_string(mesh.vertices.rows()) : ""));
            }
            if (k == 0) first = idx;
            if (k >= 2) faces.emplace_back(first, prev, idx);  // fan triangulation
            prev = idx;
          }
          continue;
        }
        const double value = body.value(p.type, p.name);
        for (int d = 0; d < 3; ++d) {
          if (static_cast<int>(pi) == xyz[d]) v[d] = value;
          if (static_cast<int>(pi) == nxyz[d]) n[d] = value;
        }
      }
      body.end_element();
      if (is_vertex) {
        if (!v.allFinite() || !n.allFinite())
          body.fail("vertex " + std::to_string(row) + " is NaN or infinite");
        mesh.vertices.row(static_cast<Eigen::Index>(row)) = v.transpose();
        if (have_normals) mesh.vertex_normals.row(static_cast<Eigen::Index>(row)) = n.transpose();
      }
    }
  }
  if (!have_vertices) throw FormatError(file, "", "the file has no vertex element");
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (faces[i][k] >= mesh.vertices.rows()) {  // faces came before the vertices
        throw FormatError(file, "",
                          "face " + std::to_string(i) + " refers to vertex " +
                              std::to_string(faces[i][k]) + " of " +
                              std::to_string(mesh.vertices.rows()));
      }
    }
    mesh.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  }
  if (mesh.face_count() > 0) {
    Points file_normals = mesh.vertex_normals;
    compute_normals(mesh);
    if (have_normals) mesh.vertex_normals = file_normals;
  }
  return mesh;
}

void write_ply(const std::filesystem::path& path, const TriangleMesh& mesh, Encoding encoding) {
  require_finite(mesh.vertices, path.string() + " vertices");
  if (mesh.face_count() > 0) require_valid(mesh, path.string());
  const bool normals = mesh.vertex_normals.rows() == mesh.vertex_count() && mesh.vertex_count() > 0;
  std::string out = "ply\nformat ";
  out += encoding == Encoding::ascii                  ? "ascii"
         : encoding == Encoding::binary_little_endian ? "binary_little_endian"
                                                      : "binary_big_endian";
  out += " 1.0\ncomment written by vfreg\nelement vertex " + std::to_string(mesh.vertex_count()) +
         "\nproperty double x\nproperty double y\nproperty double z\n";
  if (normals) out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (mesh.face_count() > 0) {
    out += "element face " + std::to_string(mesh.face_count()) +
           "\nproperty list uchar int vertex_indices\n";
  }
  out += "end_header\n";
  const std::endian order =
      encoding == Encoding::binary_big_endian ? std::endian::big : std::endian::little;
  for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i) {
    double row[6];
    for (int d = 0; d < 3; ++d)
      row[d] = mesh.vertices(i, d), row[3 + d] = normals ? mesh.vertex_normals(i, d) : 0;
    for (int d = 0; d < (normals ? 6 : 3); ++d) {
      if (encoding == Encoding::ascii) {
        if (d > 0) out += ' ';
        io_detail::append_number(out, row[d]);
      } else {
        io_detail::append_binary(out, row[d], order);
      }
    }
    if (encoding == Encoding::ascii) out += '\n';
  }
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
    if (encoding == Encoding::ascii) {
      out += "3 " + std::to_string(mesh.faces(f, 0)) + ' ' + std::to_string(mesh.faces(f, 1)) +
             ' ' + std::to_string(mesh.faces(f, 2)) + '\n';
    } else {
      io_detail::append_binary(out, std::uint8_t{3}, order);
      for (int k = 0; k < 3; ++k) io_detail::append_binary(out, mesh.faces(f, k), order);
    }
  }
  io_detail::write_file(path, out);
}

}  // namespace vfreg::geometry
