#pragma once
// Internal: the weighted Procrustes step of rigid CPD (Myronenko & Song 2010, Fig. 2), shared by
// rigid CPD and the similarity part of nonrigid CPD, and its point-to-plane refinement.

#include "vfreg/geometry/transform.hpp"
#include "vfreg/registration/estep.hpp"

namespace vfreg::registration::detail {

// Weighted means and the cross-covariance X̂ᵀPᵀŶ, computed from P1, Pt1 and PX alone.
struct Moments {
  geometry::Vec3 mu_x, mu_y;
  geometry::Mat3 A;    // X̂ᵀ·Pᵀ·Ŷ
  double xPx = 0.0;    // tr(X̂ᵀ d(Pᵀ1) X̂)
  geometry::Mat3 YPY;  // Ŷᵀ d(P1) Ŷ
};
Moments moments(const Points& X, const Points& Y, const EStepResult& e);

struct Procrustes {
  geometry::Similarity S;  // x ≈ s·R·y + t
  double trAR = 0.0;       // tr(AᵀR)
  double yPy = 0.0;        // tr(Ŷᵀ d(P1) Ŷ)
};
// R = U·diag(1, 1, det(UVᵀ))·Vᵀ from the SVD of A; s = tr(AᵀR)/yPy when `scale`, else 1.
Procrustes procrustes(const Moments& m, bool scale);

// The rigid motion of S refined toward the point-to-plane fit of Y's centroids to their data:
// Gauss–Newton steps on Σ_m P1_m·(n_m·(x̄_m − S(y_m)))², x̄_m = PX_m / P1_m, with n_m Y's normal
// turned by S (its sign does not matter). Each step is damped toward where it starts by `damping`
// × the mean eigenvalue of its Gauss–Newton matrix, so that a direction the surface does not pin
// (a slide along a plane) stays where the step began. Centroids without weight or a usable normal (|n|² < 1/4)
// do not count. S's scale is kept.
geometry::Similarity plane_refine(const EStepResult& e, const Points& Y, const Points& normals,
                                  geometry::Similarity S, int steps = 3, double damping = 1e-3);

// A similarity of the normalized frame, in the caller's frame: N⁻¹ ∘ S ∘ N.
geometry::Similarity denormalize(const geometry::Similarity& s, const geometry::Normalization& n);

}  // namespace vfreg::registration::detail
