#include "vfreg/robot/sim/psm_sim.hpp"

#include <algorithm>
#include <cmath>

namespace vfreg::robot {

SimPsm::SimPsm(const PsmSimOptions& o, const PsmKinematics& k)
    : o_(o), k_(k), q_(o.initial), goal_(o.initial), setpoint_(o.initial) {
  update_kinematics();
  measured_cp_ = pose_;
}

void SimPsm::update_kinematics() {
  const Vec6 v = k_.jacobian(q_, &pose_) * q_dot_;
  velocity_.linear = v.head<3>();
  velocity_.angular = v.tail<3>();
}

Capabilities SimPsm::capabilities() const {
  Capabilities c;
  c.rate_hz = o_.rate_hz;
  c.has_orientation = true;
  c.servo_jp = true;
  return c;
}

void SimPsm::read(double time) {
  if (stalled_) return;
  time_ = time;
  measured_cp_ = pose_;
  measured_cv_ = velocity_;
}

JointState SimPsm::measured_js() const {
  JointState s;
  s.count = 6;
  s.position.head<6>() = q_;
  s.velocity.head<6>() = q_dot_;
  return s;
}

void SimPsm::disable() {
  state_ = OperatingState::disabled;
  goal_ = setpoint_ = q_;  // hold here (the brakes' job on the real arm)
  goal_velocity_.setZero();
}

Status SimPsm::hold() {
  goal_ = setpoint_ = q_;
  goal_velocity_.setZero();
  holding_ = true;
  return Status::ok;
}

Status SimPsm::servo_jp(const JointVector& goal) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  const Vec6 g = goal.head<6>();
  if (!g.allFinite()) return Status::invalid;
  const Vec6 next = g.cwiseMax(k_.lower()).cwiseMin(k_.upper());  // never past the joint limits
  goal_velocity_ = (next - goal_) * (o_.rate_hz / steps_since_goal_);
  goal_ = next;
  steps_since_goal_ = 0;
  holding_ = false;
  return Status::ok;
}

void SimPsm::step() {
  const double dt = 1.0 / o_.rate_hz;
  ++steps_since_goal_;
  // Interpolate toward the goal at the goals' own rate, then servo on the setpoint.
  Vec6 feed_forward = Vec6::Zero();
  for (int i = 0; i < 6; ++i) {
    const double remaining = goal_[i] - setpoint_[i];
    const double step = goal_velocity_[i] * dt;
    if (step != 0.0 && remaining * step > 0.0 && std::abs(step) < std::abs(remaining)) {
      setpoint_[i] += step;
      feed_forward[i] = goal_velocity_[i];
    } else {
      setpoint_[i] = goal_[i];
    }
  }
  Vec6 v = o_.position_gain_1_s * (setpoint_ - q_) + feed_forward;
  v = v.cwiseMax(-o_.max_velocity).cwiseMin(o_.max_velocity);
  const Vec6 dv_max = o_.max_acceleration * dt;
  q_dot_ = q_dot_ + (v - q_dot_).cwiseMax(-dv_max).cwiseMin(dv_max);
  q_ += q_dot_ * dt;
  for (int i = 0; i < 6; ++i) {  // hard stops
    if (q_[i] < k_.joints[i].lower || q_[i] > k_.joints[i].upper) {
      q_[i] = std::clamp(q_[i], k_.joints[i].lower, k_.joints[i].upper);
      q_dot_[i] = 0.0;
    }
  }
  update_kinematics();
}

Vec3 SimPsm::true_tip() const {
  const Pose& T = pose_;
  if (!(o_.lateral_stiffness_N_m > 0.0)) return T.translation();
  // The shaft runs from the RCM (origin of the base) to the wrist: only force across it bends it.
  const Vec3 axis = (T.translation() - k_.base.translation()).normalized();
  const Vec3 lateral = tip_force_ - tip_force_.dot(axis) * axis;
  return T.translation() + lateral / o_.lateral_stiffness_N_m;
}

}  // namespace vfreg::robot
