#pragma once
// What the robot interfaces exchange: SE(3) poses, twists, wrenches, joint states, operating
// states, in SI units (m, rad, s, N, N·m) as CRTK and the dVRK use. Fixed sizes only: every value
// here crosses a control cycle.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vfreg::robot {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;  // T_reference_moving, e.g. T_base_tip

struct Twist {
  Vec3 linear = Vec3::Zero();   // m/s
  Vec3 angular = Vec3::Zero();  // rad/s
};

struct Wrench {
  Vec3 force = Vec3::Zero();   // N
  Vec3 torque = Vec3::Zero();  // N·m
};

struct StampedWrench {
  Wrench wrench;
  double time = 0.0;  // s; 0: invalid (CRTK)
};

constexpr int kMaxJoints = 7;
using JointVector = Eigen::Matrix<double, kMaxJoints, 1>;

struct JointState {
  int count = 0;                               // joints in use (6 for the PSM)
  JointVector position = JointVector::Zero();  // rad or m
  JointVector velocity = JointVector::Zero();
  JointVector effort = JointVector::Zero();
};

// CRTK operating states.
enum class OperatingState { disabled, enabled, paused, fault };

// What a real-time call returns instead of throwing.
enum class Status {
  ok,
  not_supported,  // this backend does not take that command
  invalid,        // NaN/Inf or out-of-range input; ignored, the previous command stays
  not_ready,      // not enabled
};

// What a backend can do.
struct Capabilities {
  double rate_hz = 1000.0;      // its low-level loop rate
  bool has_orientation = true;  // false: positions only (the Cartesian stage, a 3-D device)
  bool servo_cp = false, servo_cv = false, servo_jp = false, servo_cf = false, servo_ci = false;
};

// What a positions-only backend (has_orientation = false) reports: identity rotation, no spin.
inline Pose position_pose(const Vec3& p) {
  Pose T = Pose::Identity();
  T.translation() = p;
  return T;
}
inline Twist linear_twist(const Vec3& v) {
  return {v, Vec3::Zero()};
}

}  // namespace vfreg::robot
