#pragma once
// The PSM wrist orientation optimizer of section 3.2 (eq. 2): with the tip position held where
// it is commanded, turn the wrist to maximize n̂ᵀ(−ẑ_g) + ŷ_eᵀ·x̂_g⊥ — the probe axis against the
// surface normal (γ → 0) and the gripper's x along ŷ_e, the stiffest wrist direction across the
// motion (φ → 0) — within the joint limits; where the optimum is out of reach, the best
// reachable. A fixed number of null-space gradient steps: real-time safe.

#include "vfreg/robot/control/psm_kinematics.hpp"

namespace vfreg::robot {

struct WristOptimizerOptions {
  int iterations = 200;
  double step = 0.5;           // gradient step in the null space of the position task
  double position_gain = 1.0;  // pulls the tip back to p_des each step (fraction of error)
  double limit_margin = 1e-3;  // rad / m inside each joint limit
};

struct WristResult {
  Vec6 q = Vec6::Zero();
  double objective = 0.0;  // eq. 2, at most 2
  double gamma = 0.0;      // rad, angle between ẑ_g and −n̂
  double phi = 0.0;        // rad, angle between ŷ_e and x̂_g projected on the tangent plane
  double position_error_m = 0.0;
};

// n̂: surface normal (unit, out of the surface); motion: the exploration's moving direction
// (projected on the tangent plane for x̂_e); p_des: the tip position to hold; q0: where to start.
WristResult optimize_wrist(const PsmKinematics& kinematics, const Vec6& q0, const Vec3& p_des,
                           const Vec3& normal, const Vec3& motion,
                           const WristOptimizerOptions& options = {});

// The objective of eq. 2 and its angles for a tip orientation.
WristResult wrist_objective(const Mat3& R_base_tip, const Vec3& normal, const Vec3& motion);

}  // namespace vfreg::robot
