#pragma once
// How well surface samples pin a rigid pose (Gelfand et al. 2003, "Geometrically stable sampling
// for the ICP algorithm"): a small rotation ω and translation t move a sample p with normal n by
// n·(ω × p + t) off its surface, so the point-to-plane information of the set is
// H = Σ J Jᵀ / N with J = [p × n; n], in a frame centred on the samples and scaled by their RMS
// radius. Directions H holds weakly (a slide along a flat patch, a turn about a cylinder's axis)
// are the ones a registration can get wrong without the data seeing it.

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

// The sums PoseStability is made of, kept so that samples can be added one at a time and the
// stability rebuilt in O(1) (a planner trying a few candidate contacts on top of many recorded
// ones). Relative to the first sample added, so that far-off coordinates lose no precision.
class PoseInformation {
 public:
  void add(const Vec3& point, const Vec3& normal);
  // Throws std::invalid_argument for mismatched sizes or NaN/Inf.
  void add_all(const Points& points, const Points& normals);
  Eigen::Index count() const { return count_; }

 private:
  friend class PoseStability;
  Vec3 origin_ = Vec3::Zero();
  Vec3 sum_ = Vec3::Zero();  // Σ (p − origin)
  double sum2_ = 0.0;        // Σ ‖p − origin‖²
  // Σ J₀ J₀ᵀ, J₀ = [(p − origin) × n; n]
  Eigen::Matrix<double, 6, 6> JJ_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Index count_ = 0;
};

// The normalized frame H is taken in: centred, scaled by the RMS radius, and divided by a sample
// count.
struct PoseFrame {
  Vec3 centre = Vec3::Zero();
  double radius = 1.0;
  double count = 1.0;
};

class PoseStability {
 public:
  // `normals` unit, one per point. `regularization` is added to H's diagonal, so a direction the
  // samples do not hold at all has information `regularization` (H's translation block has trace
  // 1). Throws std::invalid_argument for no points, mismatched sizes, NaN/Inf, or
  // regularization <= 0.
  PoseStability(const Points& points, const Points& normals, double regularization = 1e-3);
  // The same from the sums (equal up to rounding). Throws std::invalid_argument for no samples
  // or regularization <= 0.
  explicit PoseStability(const PoseInformation& information, double regularization = 1e-3);
  // The same in another set's frame(): one pose prior (the regularization) for both, and samples
  // added to that set only add information, so the two sensitivities compare (before and after
  // a touch). Throws as above, or for a frame with a NaN/Inf or a radius or count <= 0.
  PoseStability(const PoseInformation& information, const PoseFrame& frame,
                double regularization = 1e-3);

  // The displacement at q of a pose error drawn from the covariance H⁻¹, as an RMS length in
  // units of the samples' RMS radius: sqrt(tr(A H⁻¹ Aᵀ)) with A = [−[u]×, I], u = (q − c) / r.
  // 1 / sqrt(info) per direction: a flat patch's in-plane slide gives about sqrt(2 / reg).
  double sensitivity(const Vec3& q) const;

  const Vec3& centre() const { return frame_.centre; }
  double radius() const { return frame_.radius; }
  const PoseFrame& frame() const { return frame_; }

 private:
  void solve(const PoseInformation& information, double regularization);  // in frame_

  PoseFrame frame_;
  Eigen::Matrix<double, 6, 6> covariance_;  // (H + reg·I)⁻¹
};

}  // namespace vfreg::geometry
