#include "vfreg/robot/model/fixture_geometry.hpp"

#include <algorithm>
#include <stdexcept>

namespace vfreg::robot {

geometry::Points Placement::to_task(const geometry::Points& p_mm) const {
  return ((p_mm * 1e-3) * R.transpose()).rowwise() + t.transpose();
}

geometry::Points Placement::to_file(const geometry::Points& p_task) const {
  return ((p_task.rowwise() - t.transpose()) * R) * 1e3;
}

std::string FixtureGeometry::check(const geometry::TriangleMesh& mesh,
                                   const geometry::Points& curve, const Eigen::VectorXd& error) {
  if (curve.rows() < 2 || curve.cols() != 3)
    return "the VF curve has " + std::to_string(curve.rows()) + " samples (needs >= 2)";
  if (!curve.allFinite()) return "the VF curve has a NaN or Inf";
  if (mesh.faces.rows() == 0) return "the mesh has no faces";
  if (mesh.vertices.rows() == 0 || !mesh.vertices.allFinite())
    return "the mesh's vertices are empty or not finite";
  if (mesh.faces.minCoeff() < 0 || mesh.faces.maxCoeff() >= mesh.vertices.rows())
    return "a face of the mesh indexes past its vertices";
  if (error.size() != 0 && error.size() != curve.rows())
    return "the curve's confidence has " + std::to_string(error.size()) + " values for " +
           std::to_string(curve.rows()) + " samples";
  if (error.size() != 0 && (!error.allFinite() || error.minCoeff() < 0.0))
    return "the curve's confidence is negative or not finite";
  const Eigen::RowVector3d lo = mesh.vertices.colwise().minCoeff(),
                           hi = mesh.vertices.colwise().maxCoeff();
  const double margin = std::max(10.0, 0.25 * (hi - lo).norm());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < curve.rows(); ++i) {
    const Eigen::RowVector3d p = curve.row(i);
    worst = std::max(worst, (p - p.cwiseMax(lo).cwiseMin(hi)).norm());
  }
  if (worst > margin)
    return "the VF curve lies " + std::to_string(static_cast<int>(worst)) +
           " mm outside the tissue's extent (allowed " + std::to_string(static_cast<int>(margin)) +
           " mm): not this tissue's curve, or not in its frame";
  return {};
}

std::shared_ptr<const FixtureGeometry> FixtureGeometry::build(int version,
                                                              geometry::TriangleMesh mesh_mm,
                                                              const geometry::Points& curve_mm,
                                                              const Eigen::VectorXd& error_mm,
                                                              const Placement& placement) {
  if (const std::string why = check(mesh_mm, curve_mm, error_mm); !why.empty())
    throw std::invalid_argument("fixture: " + why);
  mesh_mm.vertices = placement.to_task(mesh_mm.vertices);
  mesh_mm.vertex_normals.resize(0, 3);
  mesh_mm.face_normals.resize(0, 3);
  auto f = std::make_shared<FixtureGeometry>(
      FixtureGeometry{version, geometry::MeshClosestPoint(std::move(mesh_mm)),
                      placement.to_task(curve_mm), error_mm * 1e-3});
  return f;
}

}  // namespace vfreg::robot
