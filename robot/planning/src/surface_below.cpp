#include "vfreg/robot/planning/surface_below.hpp"

#include <cmath>
#include <numbers>

namespace vfreg::robot {

std::optional<geometry::MeshPoint> surface_below(const geometry::MeshClosestPoint& surface,
                                                 const Eigen::Vector2d& xy, double z_top,
                                                 const SurfaceBelowOptions& o) {
  const double min_up = std::cos(o.max_slope_deg * std::numbers::pi / 180.0);
  const geometry::TriangleMesh& mesh = surface.mesh();
  geometry::Vec3 q(xy.x(), xy.y(), z_top);
  for (int it = 0; it < o.iterations; ++it) {
    geometry::MeshPoint m = surface.closest(q);
    if (m.face < 0) return std::nullopt;
    if ((m.point.head<2>() - xy).norm() <= o.tolerance_m) {
      if (m.normal.z() < 0.0) m.normal = -m.normal;
      if (m.normal.z() < min_up) return std::nullopt;
      return m;
    }
    // The vertical line through xy meets the face's plane at z (exact once on the right face).
    const geometry::Vec3 a = mesh.corner(m.face, 0);
    geometry::Vec3 n = (mesh.corner(m.face, 1) - a).cross(mesh.corner(m.face, 2) - a);
    if (n.z() < 0.0) n = -n;
    if (!(n.z() > 1e-6 * n.norm())) return std::nullopt;  // a vertical face: beside a wall
    const double z =
        m.point.z() - (n.x() * (xy.x() - m.point.x()) + n.y() * (xy.y() - m.point.y())) / n.z();
    q = geometry::Vec3(xy.x(), xy.y(), z);
  }
  return std::nullopt;
}

}  // namespace vfreg::robot
