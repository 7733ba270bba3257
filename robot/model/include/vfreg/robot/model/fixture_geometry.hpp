#pragma once
// The robot's fixture: one immutable snapshot of the warped mesh (with its closest-point index),
// the VF curve and its per-sample estimated error, in the slave's task frame and metres, and the
// version it came from. Built off the real-time threads (it allocates); read-only afterwards, so
// any number of cycles may query it at once.

#include <memory>
#include <string>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/transform.hpp"

namespace vfreg::robot {

// Where the tissue's files (mm, their own frame) sit in the slave's task frame (m):
// p_task = R·p_mm·1e-3 + t.
struct Placement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  // m

  Eigen::Vector3d to_task(const Eigen::Vector3d& p_mm) const { return R * (p_mm * 1e-3) + t; }
  Eigen::Vector3d to_file(const Eigen::Vector3d& p_task) const {
    return R.transpose() * (p_task - t) * 1e3;
  }
  geometry::Points to_task(const geometry::Points& p_mm) const;
  geometry::Points to_file(const geometry::Points& p_task) const;
  geometry::Points normals_to_file(const geometry::Points& n_task) const { return n_task * R; }
};

struct FixtureGeometry {
  int version = 0;  // 0: the a-priori model (not updated)
  geometry::MeshClosestPoint surface;
  geometry::Points curve;              // m, task frame, in order
  Eigen::VectorXd curve_error_m;       // empty, or the estimated error of each curve sample

  // From file units (mm) through a placement. Throws std::invalid_argument with check()'s
  // message for a version the robot must not render.
  static std::shared_ptr<const FixtureGeometry> build(int version, geometry::TriangleMesh mesh_mm,
                                                      const geometry::Points& curve_mm,
                                                      const Eigen::VectorXd& curve_error_mm,
                                                      const Placement& placement);
  // Why a version must not be rendered, or empty: a curve of fewer than 2 samples, a mesh
  // without faces, a NaN or Inf anywhere, an index past the vertices, a confidence of the
  // wrong length or sign, or a curve far outside the tissue (past its mesh's bounding box by
  // more than max(10 mm, a quarter of its diagonal)). All in mm.
  static std::string check(const geometry::TriangleMesh& mesh_mm, const geometry::Points& curve_mm,
                           const Eigen::VectorXd& curve_error_mm);
};

}  // namespace vfreg::robot
