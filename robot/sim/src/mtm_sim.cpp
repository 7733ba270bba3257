#include "vfreg/robot/sim/mtm_sim.hpp"

#include "vfreg/robot/control/vf_law.hpp"

namespace vfreg::robot {

SimMtm::SimMtm(const MtmSimOptions& o) : o_(o), p_(o.initial) {}

Capabilities SimMtm::capabilities() const {
  Capabilities c;
  c.rate_hz = o_.rate_hz;
  c.has_orientation = false;
  c.servo_cf = c.servo_ci = true;
  return c;
}

Pose SimMtm::measured_cp() const {
  return position_pose(p_);
}

Twist SimMtm::measured_cv() const {
  return linear_twist(v_);
}

void SimMtm::disable() {
  state_ = OperatingState::disabled;
  wrench_ = {};
  spec_ = {};
  impedance_mode_ = false;
}

Status SimMtm::hold() {
  wrench_ = {};
  spec_ = {};
  impedance_mode_ = false;
  holding_ = true;
  return Status::ok;
}

Status SimMtm::servo_cf(const Wrench& w) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  if (!w.force.allFinite() || !w.torque.allFinite()) return Status::invalid;
  wrench_ = w;
  impedance_mode_ = false;
  holding_ = false;
  return Status::ok;
}

Status SimMtm::servo_ci(const ImpedanceSpec& s) {
  if (state_ != OperatingState::enabled) return Status::not_ready;
  if (!s.R_c.allFinite() || !s.p_c.allFinite() || !s.k_pos.allFinite() || !s.k_neg.allFinite() ||
      !s.b_pos.allFinite() || !s.b_neg.allFinite() || !s.a_pos.allFinite() || !s.a_neg.allFinite())
    return Status::invalid;
  spec_ = s;
  impedance_mode_ = true;
  holding_ = false;
  return Status::ok;
}

void SimMtm::step(const Vec3& hand) {
  const double dt = 1.0 / o_.rate_hz;
  // The LLC: Algorithm 1 at 1.5 kHz on the current state, or the wrench as sent.
  Vec3 f = impedance_mode_ ? vf_force(spec_, p_, v_) : wrench_.force;
  const double n = f.norm();
  if (n > o_.max_force_N) f *= o_.max_force_N / n;
  rendered_ = f;
  const Vec3 a =
      ((hand.allFinite() ? hand : Vec3::Zero()) + f - o_.damping_N_s_m * v_) / o_.mass_kg;
  v_ += a * dt;  // semi-implicit Euler
  p_ += v_ * dt;
}

}  // namespace vfreg::robot
