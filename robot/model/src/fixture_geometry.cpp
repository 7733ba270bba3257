#include "vfreg/robot/model/fixture_geometry.hpp"

#include <stdexcept>

namespace vfreg::robot {

geometry::Points Placement::to_task(const geometry::Points& p_mm) const {
  return ((p_mm * 1e-3) * R.transpose()).rowwise() + t.transpose();
}

geometry::Points Placement::to_file(const geometry::Points& p_task) const {
  return ((p_task.rowwise() - t.transpose()) * R) * 1e3;
}

std::shared_ptr<const FixtureGeometry> FixtureGeometry::build(int version,
                                                              geometry::TriangleMesh mesh_mm,
                                                              const geometry::Points& curve_mm,
                                                              const Eigen::VectorXd& error_mm,
                                                              const Placement& placement) {
  if (curve_mm.rows() < 2 || !curve_mm.allFinite())
    throw std::invalid_argument("fixture: the VF curve needs >= 2 finite points");
  geometry::require_errors(error_mm, curve_mm.rows(), "fixture: the curve's confidence");
  mesh_mm.vertices = placement.to_task(mesh_mm.vertices);
  mesh_mm.vertex_normals.resize(0, 3);
  mesh_mm.face_normals.resize(0, 3);
  auto f = std::make_shared<FixtureGeometry>(
      FixtureGeometry{version, geometry::MeshClosestPoint(std::move(mesh_mm)),
                      placement.to_task(curve_mm), error_mm * 1e-3});
  return f;
}

}  // namespace vfreg::robot
