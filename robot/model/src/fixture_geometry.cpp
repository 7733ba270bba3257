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
  if (error_mm.size() != 0 && error_mm.size() != curve_mm.rows())
    throw std::invalid_argument("fixture: " + std::to_string(error_mm.size()) +
                                " confidence values for " + std::to_string(curve_mm.rows()) +
                                " curve samples");
  if (error_mm.size() != 0 && (!error_mm.allFinite() || error_mm.minCoeff() < 0.0))
    throw std::invalid_argument("fixture: confidence values must be finite and >= 0");
  mesh_mm.vertices = placement.to_task(mesh_mm.vertices);
  mesh_mm.vertex_normals.resize(0, 3);
  mesh_mm.face_normals.resize(0, 3);
  auto f = std::make_shared<FixtureGeometry>(
      FixtureGeometry{version, geometry::MeshClosestPoint(std::move(mesh_mm)),
                      placement.to_task(curve_mm), error_mm * 1e-3});
  return f;
}

}  // namespace vfreg::robot
