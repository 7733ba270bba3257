#include "vfreg/geometry/io/obj.hpp"

#include <limits>

#include "parse_support.hpp"

namespace vfreg::geometry {

TriangleMesh read_obj(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = io_detail::read_file(path);
  io_detail::Lines lines(file, data);
  std::vector<Vec3> vertices, normals;
  std::vector<Eigen::Vector3i> faces;
  std::vector<std::pair<std::int64_t, size_t>> pending;  // face corners seen before their vertex
  std::string_view line;
  while (lines.next(line)) {
    const auto hash = line.find('#');
    const auto t = io_detail::split(hash == std::string_view::npos ? line : line.substr(0, hash));
    if (t.empty()) continue;
    if (t[0] == "v" || t[0] == "vn") {
      if (t.size() < 4)
        lines.fail(t[0] == "v" ? "a 'v' line needs x y z" : "a 'vn' line needs x y z");
      const Vec3 v(lines.number_at(t[1], "x"), lines.number_at(t[2], "y"),
                   lines.number_at(t[3], "z"));
      (t[0] == "v" ? vertices : normals).push_back(v);
    } else if (t[0] == "f") {
      if (t.size() < 4) lines.fail("a face needs at least 3 corners");
      std::int32_t first = 0, prev = 0;
      for (size_t k = 1; k < t.size(); ++k) {
        const auto corner = t[k].substr(0, t[k].find('/'));
        long long idx = lines.integer_at(corner, "a face vertex index");
        const auto n = static_cast<long long>(vertices.size());
        if (idx < 0)
          idx += n;  // relative to the vertices so far
        else if (idx > 0)
          --idx;  // OBJ counts from 1
        else
          lines.fail("face vertex index 0 (OBJ indices start at 1)");
        if (idx < 0 || idx > std::numeric_limits<std::int32_t>::max()) {
          lines.fail("face refers to vertex " + std::string(corner) + " of " + std::to_string(n));
        }
        if (idx >= n) pending.emplace_back(idx, lines.number());
        const auto i = static_cast<std::int32_t>(idx);
        if (k == 1) first = i;
        if (k >= 3) faces.emplace_back(first, prev, i);
        prev = i;
      }
    }
  }
  for (const auto& [idx, at] : pending) {
    if (idx >= static_cast<std::int64_t>(vertices.size())) {
      throw FormatError(file, "line " + std::to_string(at),
                        "face refers to vertex " + std::to_string(idx + 1) + " but the file has " +
                            std::to_string(vertices.size()));
    }
  }
  if (vertices.empty()) throw FormatError(file, "", "the file has no 'v' lines");
  TriangleMesh mesh;
  mesh.vertices = io_detail::to_points(vertices);
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    mesh.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  if (!faces.empty()) compute_normals(mesh);
  if (normals.size() == vertices.size()) {
    mesh.vertex_normals = io_detail::to_points(normals);
  }
  return mesh;
}

void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  require_finite(mesh.vertices, path.string() + " vertices");
  if (mesh.face_count() > 0) require_valid(mesh, path.string());
  const bool normals = mesh.vertex_normals.rows() == mesh.vertex_count() && mesh.vertex_count() > 0;
  std::string out = "# written by vfreg\n";
  auto row = [&](const char* tag, const Points& p, Eigen::Index i) {
    out += tag;
    for (int d = 0; d < 3; ++d) out += ' ', io_detail::append_number(out, p(i, d));
    out += '\n';
  };
  for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i) row("v", mesh.vertices, i);
  if (normals) {
    for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i) row("vn", mesh.vertex_normals, i);
  }
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const auto i = std::to_string(mesh.faces(f, k) + 1);
      out += ' ' + i + (normals ? "//" + i : "");
    }
    out += '\n';
  }
  io_detail::write_file(path, out);
}

}  // namespace vfreg::geometry
