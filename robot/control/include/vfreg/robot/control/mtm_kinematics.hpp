#pragma once
// dVRK MTM (right) kinematics from the dVRK's standard-DH table (share/kinematic/MTMR.json, in
// REFERENCE.md): forward kinematics to the gimbal and the linear part of the geometric Jacobian,
// for rendering a Cartesian force as joint efforts, τ = J_vᵀ·f (the dVRK's own servo_cf does
// J_bodyᵀ·[F; τ]). Fixed sizes: real-time safe.

#include <array>

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Jacobian3x7 = Eigen::Matrix<double, 3, 7>;

struct StandardDhJoint {
  double alpha, a, d, offset;  // RotZ(θ + offset)·TransZ(d)·TransX(a)·RotX(α); all revolute
  double lower, upper;         // rad
};

struct MtmKinematics {
  std::array<StandardDhJoint, 7> joints;

  static MtmKinematics mtm_right();

  Pose forward(const Vec7& q) const;  // T_base_gimbal
  // ∂p/∂q of the gimbal's position, base frame; the pose too when asked, from the same pass.
  Jacobian3x7 position_jacobian(const Vec7& q, Pose* T_base_tip = nullptr) const;
};

}  // namespace vfreg::robot
