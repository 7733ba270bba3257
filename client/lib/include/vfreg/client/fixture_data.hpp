#pragma once
// One fixture as the robot renders it: what the thin link decodes of a fixture version.

#include <Eigen/Core>
#include <string>

#include "vfreg/api/fit_check.hpp"
#include "vfreg/geometry/mesh.hpp"

namespace vfreg::client {

// The warped mesh, the VF curve, its per-sample estimated error (empty when the server gives
// none) and its version (0: the a-priori model, not yet updated).
struct FixtureData {
  std::string name;
  int version = 0;
  geometry::TriangleMesh mesh;          // mm
  geometry::Points curve;               // mm, in order along the curve
  Eigen::VectorXd curve_confidence_mm;  // empty, or one per curve row
  api::FitCheck fit_check;              // suspect: the robot keeps the previous version
  // Made from a batch of an exploration still under way (issue 29), not from every contact: the
  // exploration's final version supersedes it. What the robot does with one is its own choice.
  bool provisional = false;
};

}  // namespace vfreg::client
