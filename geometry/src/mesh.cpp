#include "vfreg/geometry/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vfreg::geometry {

void compute_normals(TriangleMesh& mesh) {
  mesh.face_normals.setZero(mesh.face_count(), 3);
  mesh.vertex_normals.setZero(mesh.vertex_count(), 3);
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len == 0.0) continue;
    const Vec3 unit = n / len;
    mesh.face_normals.row(f) = unit;
    const Vec3 p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = (p[(k + 1) % 3] - p[k]).normalized();
      const Vec3 e2 = (p[(k + 2) % 3] - p[k]).normalized();
      const double angle = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0));
      mesh.vertex_normals.row(mesh.faces(f, k)) += angle * unit.transpose();
    }
  }
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v) {
    const double len = mesh.vertex_normals.row(v).norm();
    if (len > 0.0) mesh.vertex_normals.row(v) /= len;
  }
}

void require_valid(const TriangleMesh& mesh, std::string_view what) {
  const std::string name(what);
  if (mesh.face_count() == 0) throw std::invalid_argument(name + ": the mesh has no faces");
  require_finite(mesh.vertices, name + " vertices");
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto idx = mesh.faces(f, k);
      if (idx < 0 || idx >= mesh.vertex_count()) {
        throw std::invalid_argument(name + ": face " + std::to_string(f) + " refers to vertex " +
                                    std::to_string(idx) + " of " +
                                    std::to_string(mesh.vertex_count()));
      }
    }
  }
  if (mesh.vertex_normals.rows() != 0 && mesh.vertex_normals.rows() != mesh.vertex_count()) {
    throw std::invalid_argument(name + ": vertex normal count does not match vertex count");
  }
  if (mesh.face_normals.rows() != 0 && mesh.face_normals.rows() != mesh.face_count()) {
    throw std::invalid_argument(name + ": face normal count does not match face count");
  }
}

double face_area(const TriangleMesh& mesh, Eigen::Index face) {
  const Vec3 a = mesh.corner(face, 0);
  return 0.5 * (mesh.corner(face, 1) - a).cross(mesh.corner(face, 2) - a).norm();
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) area += face_area(mesh, f);
  return area;
}

}  // namespace vfreg::geometry
