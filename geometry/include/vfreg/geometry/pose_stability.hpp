#pragma once
// How well surface samples pin a rigid pose (Gelfand et al. 2003, "Geometrically stable sampling
// for the ICP algorithm"): a small rotation ω and translation t move a sample p with normal n by
// n·(ω × p + t) off its surface, so the point-to-plane information of the set is
// H = Σ J Jᵀ / N with J = [p × n; n], in a frame centred on the samples and scaled by their RMS
// radius. Directions H holds weakly (a slide along a flat patch, a turn about a cylinder's axis)
// are the ones a registration can get wrong without the data seeing it.

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

class PoseStability {
 public:
  // `normals` unit, one per point. `regularization` is added to H's diagonal, so a direction the
  // samples do not hold at all has information `regularization` (H's translation block has trace
  // 1). Throws std::invalid_argument for no points, mismatched sizes, NaN/Inf, or
  // regularization <= 0.
  PoseStability(const Points& points, const Points& normals, double regularization = 1e-3);

  // The displacement at q of a pose error drawn from the covariance H⁻¹, as an RMS length in
  // units of the samples' RMS radius: sqrt(tr(A H⁻¹ Aᵀ)) with A = [−[u]×, I], u = (q − c) / r.
  // 1 / sqrt(info) per direction: a flat patch's in-plane slide gives about sqrt(2 / reg).
  double sensitivity(const Vec3& q) const;

  const Vec3& centre() const { return centre_; }
  double radius() const { return radius_; }

 private:
  Vec3 centre_ = Vec3::Zero();
  double radius_ = 1.0;
  Eigen::Matrix<double, 6, 6> covariance_;  // (H + reg·I)⁻¹
};

}  // namespace vfreg::geometry
