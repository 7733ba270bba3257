#include "tissue.hpp"

#include <cmath>

#include "vfreg/geometry/io/io.hpp"
#include "vfreg/phantom/phantom.hpp"

namespace vfreg::robot::app {

Tissue load_tissue(const std::string& phantom, const std::string& true_curve) {
  Tissue t;
  try {
    if (phantom.empty()) {
      const phantom::Phantom ph = phantom::make_phantom();
      t.mesh_mm = ph.deformed_mesh();
      t.curve_mm = ph.curve_deformed;
    } else {
      t.mesh_mm = geometry::read_mesh(phantom);
    }
    if (!true_curve.empty()) t.curve_mm = geometry::read_curve(true_curve);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  if (t.mesh_mm.face_count() == 0) throw InputError("--phantom: the mesh has no triangles");
  geometry::compute_normals(t.mesh_mm);
  return t;
}

Placement place(const Tissue& t, const std::array<double, 3>& offset_mm, double yaw_deg,
                double probe_radius_m) {
  Placement p;
  const double yaw = yaw_deg * M_PI / 180.0;
  p.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const geometry::Points v = (t.mesh_mm.vertices * 1e-3) * p.R.transpose();
  const Vec3 lo = v.colwise().minCoeff().transpose(), hi = v.colwise().maxCoeff().transpose();
  p.t = Vec3(-(lo.x() + hi.x()) / 2, -(lo.y() + hi.y()) / 2, -hi.z() - probe_radius_m - 0.005) +
        Vec3(offset_mm[0], offset_mm[1], offset_mm[2]) * 1e-3;
  return p;
}

}  // namespace vfreg::robot::app
