#include "scan_region.hpp"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace vfreg::robot::app {

geometry::Points footprint_inside(const geometry::TriangleMesh& mesh, double margin) {
  std::map<std::pair<int, int>, int> uses;  // undirected edge → faces using it
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<char> on_rim(static_cast<std::size_t>(mesh.vertex_count()), 0);
  for (const auto& [e, n] : uses)
    if (n == 1) on_rim[e.first] = on_rim[e.second] = 1;
  std::vector<Eigen::Vector2d> rim;
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v)
    if (on_rim[v]) rim.emplace_back(mesh.vertices(v, 0), mesh.vertices(v, 1));
  std::vector<Eigen::Index> kept;
  const double m2 = margin * margin;
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v) {
    const Eigen::Vector2d p(mesh.vertices(v, 0), mesh.vertices(v, 1));
    if (std::all_of(rim.begin(), rim.end(), [&](const Eigen::Vector2d& r) { return (r - p).squaredNorm() >= m2; }))
      kept.push_back(v);
  }
  geometry::Points out(static_cast<Eigen::Index>(kept.size()), 3);
  Eigen::Index first = 0;
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    out.row(i) = mesh.vertices.row(kept[i]);
    if (out(i, 0) + out(i, 1) < out(first, 0) + out(first, 1)) first = i;
  }
  if (out.rows()) out.row(0).swap(out.row(first));
  return out;
}

}  // namespace vfreg::robot::app
