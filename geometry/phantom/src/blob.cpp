#include "vfreg/phantom/blob.hpp"

#include <cmath>

#include "vfreg/geometry/primitives.hpp"

namespace vfreg::phantom {

geometry::TriangleMesh blob_mesh(int subdivisions) {
  geometry::TriangleMesh m = geometry::make_icosphere(1.0, subdivisions);
  for (Eigen::Index i = 0; i < m.vertex_count(); ++i) {
    const geometry::Vec3 v = m.vertices.row(i).transpose();
    m.vertices.row(i) << 40.0 * v.x(), 28.0 * v.y() * (1.0 + 0.2 * v.x()),
        15.0 * v.z() + 4.0 * v.x() * v.x();
  }
  geometry::compute_normals(m);
  return m;
}

geometry::Points bend_blob(const geometry::Points& p) {
  geometry::Points out = p;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double x = p(i, 0), y = p(i, 1);
    out(i, 2) += 3.0 * std::sin(x / 25.0) + 2.0 * std::exp(-(x * x + y * y) / 400.0);
    out(i, 0) += 1.5 * std::cos(y / 20.0);
  }
  return out;
}

}  // namespace vfreg::phantom
