#pragma once
// What a registration learned, as an object that moves any points (the model, its mesh vertices,
// the VF curve): T(z) = z + G(z, Y)·W for nonrigid (eq. 20), in the caller's units. A cascade
// (rigid, then nonrigid) is a sequence of stages applied in order.

#include <string>
#include <variant>
#include <vector>

#include "vfreg/geometry/transform.hpp"
#include "vfreg/registration/kernel.hpp"

namespace vfreg::registration {

using geometry::Vec3;

struct RigidStage {
  geometry::Similarity similarity;  // x ↦ s·R·x + t, caller's units
};

struct AffineStage {
  geometry::Mat3 B = geometry::Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

struct NonrigidStage {
  geometry::Normalization normalization;  // the frame the field lives in
  Points centers;                         // kernel centres, normalized (Y, or Nyström landmarks)
  Eigen::MatrixXd coefficients;           // |centers| × 3 (W, or α = M_K·Λ·QᵀW for low rank)
  Kernel kernel;                          // width in normalized units
};

using Stage = std::variant<RigidStage, AffineStage, NonrigidStage>;

class Transform {
 public:
  Transform() = default;
  explicit Transform(std::vector<Stage> stages) : stages_(std::move(stages)) {}

  Points apply(const Points& z) const;
  Vec3 apply(const Vec3& z) const;

  const std::vector<Stage>& stages() const { return stages_; }
  void append(Stage stage) { stages_.push_back(std::move(stage)); }
  // "identity", "rigid", "affine", "nonrigid", or "rigid+nonrigid" for cascades.
  std::string kind() const;

 private:
  std::vector<Stage> stages_;
};

}  // namespace vfreg::registration
