#pragma once
// Resolved-rate inverse kinematics for the PSM: joint velocities for a Cartesian velocity through
// the Jacobian, damped near singularities (damped least squares with a damping that grows as the
// smallest singular value falls) and kept inside the joint limits (a joint at a limit and pushed
// further is locked and the rest re-solved). Fixed sizes: real-time safe.

#include "vfreg/robot/control/psm_kinematics.hpp"

namespace vfreg::robot {

struct ResolvedRateOptions {
  double singular_threshold = 0.02;  // smallest singular value below which damping starts
  double max_damping = 0.05;         // λ at a singularity
  double orientation_weight = 0.05;  // m/rad: weight of angular velocity against linear
  bool position_only = false;        // track the linear velocity only (the rest of J is free)
  double limit_margin = 1e-3;        // keep this far from each joint limit (rad or m)
  Vec6 max_joint_velocity = (Vec6() << 1.0, 1.0, 0.1, 2.0, 2.0, 2.0).finished();  // rad/s, m/s
};

struct ResolvedRateResult {
  Vec6 q_dot = Vec6::Zero();
  double damping = 0.0;   // λ used
  int locked_joints = 0;  // joints held at a limit
  double scale = 1.0;     // < 1 when the joint velocity limits scaled the motion down
};

// q̇ with J·q̇ ≈ [v; ω] (base frame), for one cycle of length dt from q.
ResolvedRateResult resolved_rates(const PsmKinematics& kinematics, const Vec6& q,
                                  const Twist& twist, double dt,
                                  const ResolvedRateOptions& options = {});

}  // namespace vfreg::robot
