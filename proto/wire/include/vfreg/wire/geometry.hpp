#pragma once
// Geometry between the wire messages of proto/vfreg/v1/geometry.proto and vfreg's types: what the
// robot side needs (it links this, never the registration engine). Reading checks everything and
// throws WireError naming the field.

#include <stdexcept>
#include <string>

#include "vfreg/geometry/mesh.hpp"
#include "vfreg/v1/geometry.pb.h"

namespace vfreg::wire {

namespace v1 = ::vfreg::v1;

class WireError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Limits {
  Eigen::Index max_points = 5'000'000;  // per point set, mesh or curve
};

// Geometry. `field` names the message field in errors ("fixed", "scan.normals", ...).
geometry::PointSet from_proto(const v1::PointSet& m, const std::string& field,
                              const Limits& limits = {});
geometry::TriangleMesh from_proto(const v1::Mesh& m, const std::string& field,
                                  const Limits& limits = {});
geometry::Points from_proto(const v1::Curve& m, const std::string& field,
                            const Limits& limits = {});
void to_proto(const geometry::PointSet& set, v1::PointSet* m);
void to_proto(const geometry::Points& points, v1::PointSet* m);
void to_proto(const geometry::TriangleMesh& mesh, v1::Mesh* m);
void to_proto(const geometry::Points& curve, v1::Curve* m);

// Per-element estimated errors (mm), e.g. a fixture version's curve_confidence_mm: empty, or
// exactly `count` finite values ≥ 0.
Eigen::VectorXd errors_from_proto(const google::protobuf::RepeatedField<double>& m,
                                  Eigen::Index count, const std::string& field);

}  // namespace vfreg::wire
