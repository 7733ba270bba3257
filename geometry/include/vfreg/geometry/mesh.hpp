#pragma once
// Triangle meshes: vertices, faces, and the normals derived from them.

#include <string_view>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

struct TriangleMesh {
  Points vertices;
  Faces faces;
  Points vertex_normals;  // unit, angle-weighted; empty until compute_normals
  Points face_normals;    // unit; empty until compute_normals

  Eigen::Index vertex_count() const { return vertices.rows(); }
  Eigen::Index face_count() const { return faces.rows(); }
  Vec3 corner(Eigen::Index face, int k) const { return vertices.row(faces(face, k)).transpose(); }
};

// Fills face_normals and angle-weighted vertex_normals (the pseudo-normals of Bærentzen & Aanæs,
// which make the sign of a mesh distance exact). Degenerate faces get a zero normal.
void compute_normals(TriangleMesh& mesh);

// Throws std::invalid_argument naming `what` for: no faces, a face index outside the vertex list,
// NaN/Inf vertices, or normals whose row count does not match.
void require_valid(const TriangleMesh& mesh, std::string_view what);

double surface_area(const TriangleMesh& mesh);
double face_area(const TriangleMesh& mesh, Eigen::Index face);

}  // namespace vfreg::geometry
