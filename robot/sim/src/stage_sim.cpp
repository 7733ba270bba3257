#include "vfreg/robot/sim/stage_sim.hpp"

#include <cmath>

#include "vfreg/robot/control/projection.hpp"

namespace vfreg::robot {

SimStage::SimStage(const StageSimOptions& o) : o_(o), x_(o.initial) {}

Capabilities SimStage::capabilities() const {
  Capabilities c;
  c.rate_hz = o_.rate_hz;
  c.has_orientation = false;
  c.servo_cp = c.servo_cv = c.servo_cf = true;
  return c;
}

Pose SimStage::measured_cp() const {
  return position_pose(x_);
}

Twist SimStage::measured_cv() const {
  return linear_twist(v_);
}

JointState SimStage::measured_js() const {
  JointState s;
  s.count = 3;
  s.position.head<3>() = x_;
  s.velocity.head<3>() = v_;
  return s;
}

void SimStage::disable() {
  state_ = OperatingState::disabled;
  v_cmd_.setZero();  // hold: the velocity loop brakes to a stop
  f_cmd_.setZero();
  position_mode_ = false;
}

Status SimStage::hold() {
  v_cmd_.setZero();
  f_cmd_.setZero();
  position_mode_ = false;
  holding_ = true;
  return Status::ok;
}

Status SimStage::servo_cp(const Pose& goal) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  if (!goal.translation().allFinite()) return Status::invalid;
  x_goal_ = goal.translation();
  position_mode_ = true;
  holding_ = false;
  return Status::ok;
}

Status SimStage::servo_cv(const Twist& t) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  if (!t.linear.allFinite()) return Status::invalid;
  v_cmd_ = t.linear;
  position_mode_ = false;
  holding_ = false;
  return Status::ok;
}

Status SimStage::servo_cf(const Wrench& w) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  if (!w.force.allFinite()) return Status::invalid;
  f_cmd_ = w.force;
  holding_ = false;
  return Status::ok;
}

void SimStage::step() {
  const double dt = 1.0 / o_.rate_hz;
  if (position_mode_) {
    v_cmd_ = o_.position_gain_1_s * (x_goal_ - x_);
    const double speed = v_cmd_.norm();
    if (speed > o_.max_speed_m_s) v_cmd_ *= o_.max_speed_m_s / speed;
  }
  // LLC (Fig. 5): the force command's direction is force controlled, the rest velocity
  // controlled, with the model's mass and friction compensated.
  const Mat3 Omega = force_projection(f_cmd_);
  const Mat3 Omega_bar = Mat3::Identity() - Omega;
  Vec3 friction_model;
  for (int i = 0; i < 3; ++i)
    friction_model[i] =
        o_.viscous_N_s_m[i] * v_[i] + (std::abs(v_cmd_[i]) > o_.stiction_speed_m_s
                                           ? o_.coulomb_N[i] * (v_cmd_[i] > 0 ? 1.0 : -1.0)
                                           : 0.0);
  const Vec3 motion =
      o_.mass_kg.cwiseProduct(o_.velocity_gain_1_s * (Omega_bar * v_cmd_ - Omega_bar * v_)) +
      Omega_bar * friction_model;
  const Vec3 force = Omega * (f_cmd_ - o_.force_damping_N_s_m * v_);
  Vec3 u = motion + force;
  const double un = u.norm();
  if (un > o_.max_force_N) u *= o_.max_force_N / un;
  // Plant: per axis m·a = u + f_ext − b·v − Coulomb, sticking when slow and under the breakaway.
  for (int i = 0; i < 3; ++i) {
    const double drive = u[i] + external_[i] - o_.viscous_N_s_m[i] * v_[i];
    if (std::abs(v_[i]) < o_.stiction_speed_m_s && std::abs(drive) <= o_.coulomb_N[i]) {
      v_[i] = 0.0;
      continue;
    }
    const double sign = std::abs(v_[i]) >= o_.stiction_speed_m_s ? (v_[i] > 0 ? 1.0 : -1.0)
                                                                 : (drive > 0 ? 1.0 : -1.0);
    const double a = (drive - o_.coulomb_N[i] * sign) / o_.mass_kg[i];
    const double v_next = v_[i] + a * dt;
    // Friction cannot reverse the motion: it stops it.
    v_[i] =
        (v_[i] != 0.0 && v_next * v_[i] < 0.0 && std::abs(drive) <= o_.coulomb_N[i]) ? 0.0 : v_next;
  }
  x_ += v_ * dt;
}

}  // namespace vfreg::robot
