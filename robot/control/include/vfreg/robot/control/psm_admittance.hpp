#pragma once
// The PSM's force-controlled slave MLC of Fig. 4 (admittance type): a resolved-rates velocity
// toward x_des and an admittance velocity from the force error, each projected by eq. 1 on its
// own subspace, ẋ_cmd = Ω̄·ẋ_des + Ω·ẋ_adm. Real-time safe.

#include "vfreg/robot/control/hybrid_command.hpp"

namespace vfreg::robot {

struct PsmAdmittanceOptions {
  double position_gain_1_s = 8.0;     // ẋ_des = K·(x_des − x) + ẋ_ff
  double admittance_m_s_N = 0.02;     // ẋ_adm = −k·(f_des − n̂ᵀf_s)·n̂
  double max_speed_m_s = 0.02;        // cap on |ẋ_cmd|
  double orientation_gain_1_s = 4.0;  // ω = K·log(R_des·Rᵀ) when an orientation is held
};

struct PsmAdmittanceInput {
  HybridCommand command;
  Pose T_base_tip = Pose::Identity();  // measured
  Vec3 f_sensed = Vec3::Zero();        // force of the environment on the probe, base frame, N
  bool hold_orientation = false;
  Mat3 R_des = Mat3::Identity();  // the wrist orientation to hold (e.g. from eq. 2)
};

// The Cartesian velocity for the resolved-rates IK.
Twist psm_admittance(const PsmAdmittanceInput& input, const PsmAdmittanceOptions& options = {});

}  // namespace vfreg::robot
