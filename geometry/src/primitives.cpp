#include "vfreg/geometry/primitives.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace vfreg::geometry {

TriangleMesh make_box(const Vec3& size) {
  TriangleMesh mesh;
  const Vec3 h = 0.5 * size;
  mesh.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.row(i) << ((i & 1) ? h.x() : -h.x()), ((i & 2) ? h.y() : -h.y()),
        ((i & 4) ? h.z() : -h.z());
  }
  mesh.faces.resize(12, 3);
  mesh.faces << 0, 2, 1, 1, 2, 3,  // -z
      4, 5, 6, 5, 7, 6,            // +z
      0, 1, 4, 1, 5, 4,            // -y
      2, 6, 3, 3, 6, 7,            // +y
      0, 4, 2, 2, 4, 6,            // -x
      1, 3, 5, 3, 7, 5;            // +x
  compute_normals(mesh);
  return mesh;
}

TriangleMesh make_icosphere(double radius, int subdivisions) {
  if (!(radius > 0.0) || subdivisions < 0 || subdivisions > 8) {
    throw std::invalid_argument("make_icosphere: radius must be > 0 and subdivisions in 0..8");
  }
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int idx = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, idx);
      return idx;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) mesh.vertices.row(i) = radius * v[i].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) mesh.faces.row(i) = f[i].transpose();
  compute_normals(mesh);
  return mesh;
}

TriangleMesh make_height_field(const std::function<double(double, double)>& height,
                               const HeightFieldOptions& o) {
  if (o.cells_x < 1 || o.cells_y < 1 || !(o.size_x > 0.0) || !(o.size_y > 0.0)) {
    throw std::invalid_argument("make_height_field: sizes must be > 0 and cells >= 1");
  }
  TriangleMesh mesh;
  const int nx = o.cells_x + 1, ny = o.cells_y + 1;
  mesh.vertices.resize(static_cast<Eigen::Index>(nx) * ny, 3);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = -0.5 * o.size_x + o.size_x * i / o.cells_x;
      const double y = -0.5 * o.size_y + o.size_y * j / o.cells_y;
      mesh.vertices.row(static_cast<Eigen::Index>(j) * nx + i) << x, y, height(x, y);
    }
  }
  mesh.faces.resize(2 * static_cast<Eigen::Index>(o.cells_x) * o.cells_y, 3);
  Eigen::Index f = 0;
  for (int j = 0; j < o.cells_y; ++j) {
    for (int i = 0; i < o.cells_x; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      mesh.faces.row(f++) << a, b, d;
      mesh.faces.row(f++) << a, d, c;
    }
  }
  compute_normals(mesh);
  return mesh;
}

}  // namespace vfreg::geometry
