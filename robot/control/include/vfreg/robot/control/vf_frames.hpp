#pragma once
// The model-mediated virtual fixtures of section 2.3, as impedance specs for Algorithm 1, built
// each TeleOp cycle from the current fixture geometry (the warped mesh and the VF curve, in the
// master frame, metres). Real-time safe: closest-point queries on prebuilt indices only.

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot {

// A right-handed frame whose Z is `z` (unit), X the part of `x_hint` orthogonal to it (or any).
Mat3 frame_from(const Vec3& z, const Vec3& x_hint);

struct SurfaceFollowingOptions {
  double stiffness_N_m = 800.0;  // |k⁻| along the normal: resists pushing below the surface
  double damping_N_s_m = 5.0;    // |b⁻| along the normal
  double bias_N = 0.0;           // a⁻: a constant push back (outward) while below the surface
};

struct CurveFollowingOptions {
  double activation_distance_m = 0.005;  // the curve VF renders only this close to the curve
  double stiffness_N_m = 400.0;          // |k±| along Y (across the curve, in the tangent plane)
  double damping_N_s_m = 3.0;            // |b±| along Y
};

// Fig. 7: origin the closest surface point, +Z its normal, k⁺ = 0 and a large negative k⁻ on Z
// (nothing above the surface, a wall below it), X and Y free. Gains are signed as in
// Algorithm 1: a restoring spring has k < 0. Disabled for an empty mesh.
ImpedanceSpec surface_following(const geometry::MeshClosestPoint& surface, const Vec3& p,
                                const SurfaceFollowingOptions& options = {});

// Fig. 8: origin the closest curve point, X its tangent (free), Z the surface normal there
// (free: the surface VF holds it), Y = Z × X with large gains both ways. Disabled beyond the
// activation distance or for a curve of fewer than 2 points.
ImpedanceSpec curve_following(const geometry::MeshClosestPoint& surface,
                              const geometry::Points& curve, const Vec3& p,
                              const CurveFollowingOptions& options = {});

}  // namespace vfreg::robot
