#pragma once
// What the full client's calls return: the wire's records in vfreg's geometry and the plain
// types of vfreg::api, nothing of the engine (the server's side keeps its own records, with what
// stays in process: a version's options, a model's curve fit).

#include <optional>

#include "vfreg/api/fit_check.hpp"
#include "vfreg/api/model_info.hpp"
#include "vfreg/api/registration_stats.hpp"
#include "vfreg/client/fixture_data.hpp"
#include "vfreg/geometry/correspondences.hpp"
#include "vfreg/v1/geometry.pb.h"

namespace vfreg::client {

// A Register call's result. The transform stays in the wire's form: the server applies it
// (Client::apply); the engine decodes it where it is linked.
struct Registered {
  geometry::Points moved;                     // T(Y), mm
  v1::Transform transform;                    // T
  geometry::Correspondences correspondences;  // L_corr, when asked for
  api::RegistrationStats stats;
  api::FitCheck fit_check;
};

// A fixture version as the server sends it: what the robot renders, and P̌_a, L_corr, T2's stats
// and each mesh vertex's estimated error.
struct FixtureVersion : FixtureData {
  geometry::PointSet points;  // P̌_a, mm
  geometry::Correspondences correspondences;
  api::RegistrationStats stats;
  Eigen::VectorXd vertex_confidence_mm;  // empty, or one per mesh vertex
};

// The a-priori model M_a (paper section 4.1) as the server keeps it.
struct Model {
  api::ModelInfo info;
  geometry::TriangleMesh mesh;       // the a-priori mesh (model frame)
  geometry::PointSet points;         // P_a with the mesh normals
  geometry::Points curve;            // C_a
  geometry::Points curve_digitized;  // C_dig_a, in the model frame
};

struct ModelCreated {
  api::ModelInfo info;
  std::optional<api::RegistrationStats> laser_stats;  // T1's, when a laser scan was given
};

}  // namespace vfreg::client
