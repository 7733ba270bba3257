#pragma once
// Exact closest point on a triangle mesh through a bounding-volume hierarchy, with the signed
// distance used by the surface-following VF of section 2.3 (below the surface is negative).

#include <vector>

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

struct MeshPoint {
  Vec3 point = Vec3::Zero();        // closest point on the surface
  Eigen::Index face = -1;           // the face it lies on
  Vec3 barycentric = Vec3::Zero();  // weights of the face's corners 0, 1, 2
  Vec3 normal = Vec3::Zero();       // unit normal interpolated from the vertex normals
  double distance = 0.0;            // signed: negative inside (closed) or below (open surface)
};

class MeshClosestPoint {
 public:
  // Validates the mesh (std::invalid_argument), computes missing normals and builds the index.
  explicit MeshClosestPoint(TriangleMesh mesh);

  // Real-time safe: no allocation, no lock; const and thread-safe.
  MeshPoint closest(const Vec3& query) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Vec3 lo, hi;
    int first = 0;  // leaf: first slot in order_; inner: index of the right child
    int count = 0;  // leaf: triangle count; inner: 0 (left child is the next node)
  };
  int build(int begin, int end, std::vector<Vec3>& centroids);

  TriangleMesh mesh_;
  Points pseudo_face_;    // unit face normals computed here (sign test)
  Points pseudo_vertex_;  // angle-weighted vertex pseudo-normals (sign test)
  Points pseudo_edge_;    // 3 rows per face: edge k runs from corner k to corner k+1
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5),
// with its barycentric weights. Degenerate triangles fall back to their edges.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                               Vec3& barycentric);

}  // namespace vfreg::geometry
