#include "vfreg/geometry/io/io.hpp"

#include <algorithm>
#include <cctype>

#include "vfreg/geometry/io/markups.hpp"
#include "vfreg/geometry/io/obj.hpp"
#include "vfreg/geometry/io/ply.hpp"
#include "vfreg/geometry/io/stl.hpp"
#include "vfreg/geometry/io/xyz.hpp"

namespace vfreg::geometry {
namespace {

TriangleMesh as_vertices(const PointSet& set) {
  TriangleMesh mesh;
  mesh.vertices = set.points;
  mesh.vertex_normals = set.normals;
  return mesh;
}

}  // namespace

FileFormat format_of(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  auto ends = [&](std::string_view suffix) {
    return name.size() > suffix.size() && name.ends_with(suffix);
  };
  if (ends(".mrk.json")) return FileFormat::markups;
  if (ends(".stl")) return FileFormat::stl;
  if (ends(".ply")) return FileFormat::ply;
  if (ends(".obj")) return FileFormat::obj;
  if (ends(".xyz") || ends(".txt") || ends(".pts")) return FileFormat::xyz;
  if (ends(".csv")) return FileFormat::csv;
  throw FormatError(path.string(), "",
                    "unknown file type (expected .stl .ply .obj .xyz .txt .csv or .mrk.json)");
}

TriangleMesh read_mesh(const std::filesystem::path& path) {
  TriangleMesh mesh;
  switch (format_of(path)) {
    case FileFormat::stl:
      mesh = read_stl(path);
      break;
    case FileFormat::ply:
      mesh = read_ply(path);
      break;
    case FileFormat::obj:
      mesh = read_obj(path);
      break;
    default:
      throw FormatError(path.string(), "", "not a mesh format (use .stl, .ply or .obj)");
  }
  if (mesh.face_count() == 0)
    throw FormatError(path.string(), "", "the file has vertices but no faces");
  return mesh;
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                const WriteOptions& o) {
  switch (format_of(path)) {
    case FileFormat::stl:
      return write_stl(path, mesh, o.encoding);
    case FileFormat::ply:
      return write_ply(path, mesh, o.encoding);
    case FileFormat::obj:
      return write_obj(path, mesh);
    default:
      throw FormatError(path.string(), "", "not a mesh format (use .stl, .ply or .obj)");
  }
}

PointSet read_point_set(const std::filesystem::path& path) {
  switch (format_of(path)) {
    case FileFormat::stl: {
      const TriangleMesh m = read_stl(path);
      return {m.vertices, m.vertex_normals};
    }
    case FileFormat::ply:
    case FileFormat::obj: {
      const TriangleMesh m = format_of(path) == FileFormat::ply ? read_ply(path) : read_obj(path);
      if (m.vertex_count() == 0) throw FormatError(path.string(), "", "the file holds no points");
      return {m.vertices, m.vertex_normals};
    }
    case FileFormat::xyz:
    case FileFormat::csv:
      return read_xyz(path);
    case FileFormat::markups:
      return {read_markups(path).points, {}};
  }
  return {};
}

void write_point_set(const std::filesystem::path& path, const PointSet& set,
                     const WriteOptions& o) {
  require_valid(set, path.string());
  switch (format_of(path)) {
    case FileFormat::ply:
      return write_ply(path, as_vertices(set), o.encoding);
    case FileFormat::obj:
      return write_obj(path, as_vertices(set));
    case FileFormat::xyz:
      return write_xyz(path, set, TextDelimiter::space);
    case FileFormat::csv:
      return write_xyz(path, set, TextDelimiter::comma);
    case FileFormat::markups:
      return write_markups(path, {set.points, CoordinateSystem::LPS, "Fiducial", {}});
    case FileFormat::stl:
      throw FormatError(path.string(), "", "STL holds triangles, not points");
  }
}

Points read_curve(const std::filesystem::path& path) {
  if (format_of(path) == FileFormat::markups) return read_markups(path).points;
  return read_point_set(path).points;
}

void write_curve(const std::filesystem::path& path, const Points& curve, const WriteOptions& o) {
  if (format_of(path) == FileFormat::markups) {
    return write_markups(path, {curve, CoordinateSystem::LPS, "Curve", {}});
  }
  write_point_set(path, {curve, {}}, o);
}

}  // namespace vfreg::geometry
