#include "vfreg/robot/hw/dvrk/mtm_arm.hpp"

#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::dvrk {

DvrkMtm::DvrkMtm(const StreamerLinkOptions& options, MtmEffort effort, const MtmKinematics& kinematics)
    : arm_(options), effort_(effort), k_(kinematics) {}

std::string DvrkMtm::not_ready_reason() {
  StampedFeedback seen;
  std::string why = arm_.not_ready_reason(&seen);
  if (!why.empty()) return why;
  const ArmFeedback& a = seen.arm;
  const std::string who = arm_.link().options().name;
  if (effort_ == MtmEffort::impedance && a.measured_cp_time <= 0.0) return who + ": measured_cp not valid yet";
  if (effort_ == MtmEffort::joint && a.measured_js_time <= 0.0)
    return who + ": measured_js not valid yet (servo_jf needs the joints; is it in the streamer's read-commands?)";
  if (effort_ == MtmEffort::joint && a.measured_js.count != 7)
    return who + ": measured_js has " + std::to_string(a.measured_js.count) + " joints, an MTM 7";
  return {};
}

Capabilities DvrkMtm::capabilities() const {
  Capabilities c;
  c.rate_hz = 1500.0;
  c.has_orientation = true;
  c.servo_cf = true;  // impedance: the zero wrench only; joint: forces
  c.servo_ci = true;
  return c;
}

void DvrkMtm::read(double time) {
  (void)time;
  arm_.update();
  const ArmFeedback& a = arm_.arm();
  if (effort_ == MtmEffort::joint) {  // the pose of the same table the efforts are mapped with
    if (!arm_.fresh(arm_.stamped().measured_js_ns) || a.measured_js_time <= 0.0 || a.measured_js.count != 7) {
      time_ = 0.0;
      return;
    }
    time_ = a.measured_js_time;
    const std::int64_t arrived = arm_.stamped().measured_js_ns;
    if (arrived == kinematics_ns_) return;  // read faster than the console streams
    kinematics_ns_ = arrived;
    const Vec7 q = a.measured_js.position.head<7>();
    J_ = k_.position_jacobian(q, &measured_cp_);
    measured_cv_.linear = J_ * a.measured_js.velocity.head<7>();
    measured_cv_.angular.setZero();
    return;
  }
  if (!arm_.fresh(arm_.stamped().measured_cp_ns) || a.measured_cp_time <= 0.0) {
    time_ = 0.0;
    return;
  }
  measured_cp_ = a.measured_cp;
  measured_cv_ = a.measured_cv_time > 0.0 ? a.measured_cv : Twist{};
  time_ = a.measured_cp_time;
}

Status DvrkMtm::servo_cf(const Wrench& w) {
  Status st = Status::ok;
  if (!w.force.allFinite() || !w.torque.allFinite()) {
    st = Status::invalid;
  } else if (!w.torque.isZero(0.0) || (effort_ == MtmEffort::impedance && !w.force.isZero(0.0))) {
    st = Status::not_supported;
  } else if (arm_.state() != OperatingState::enabled) {
    st = Status::not_ready;
  }
  pending_ = st == Status::ok;  // a refused command clears what was pending
  if (st != Status::ok) return st;
  spec_ = ImpedanceSpec{};  // disabled: zero gains
  wrench_ = w;
  wrench_mode_ = true;
  return Status::ok;
}

Status DvrkMtm::servo_ci(const ImpedanceSpec& s) {
  Status st = Status::ok;
  if (!s.R_c.allFinite() || !s.p_c.allFinite() || !s.k_pos.allFinite() || !s.k_neg.allFinite() ||
      !s.b_pos.allFinite() || !s.b_neg.allFinite() || !s.a_pos.allFinite() || !s.a_neg.allFinite()) {
    st = Status::invalid;
  } else if (arm_.state() != OperatingState::enabled) {
    st = Status::not_ready;
  }
  pending_ = st == Status::ok;
  if (st != Status::ok) return st;
  spec_ = s;
  wrench_mode_ = false;
  return Status::ok;
}

Status DvrkMtm::hold() {
  ArmCommand c;  // zero force on the hand first
  if (effort_ == MtmEffort::joint) {
    c.kind = ArmCommand::Kind::servo_jf;
    c.joints = 7;
  } else {
    c.kind = ArmCommand::Kind::servo_ci;  // a disabled spec: all-zero gains
  }
  c.written_ns = rt::monotonic_ns();
  spec_ = ImpedanceSpec{};
  wrench_ = Wrench{};
  pending_ = false;
  arm_.link().hold(c);
  return Status::ok;
}

bool DvrkMtm::holding() const {
  const std::int64_t sent = arm_.link().hold_sent_ns();
  return sent > 0 && arm_.stamped().received_ns > sent + arm_.link().period_ns() &&
         arm_.arm().state_known;
}

void DvrkMtm::write_joint_effort() {
  // Algorithm 1 here, at this loop's rate, at the pose of the last read; τ = J_vᵀ·f.
  const Vec3 f = time_ > 0.0 ? (wrench_mode_ ? wrench_.force
                                             : vf_force(spec_, measured_cp_.translation(), measured_cv_.linear))
                             : Vec3::Zero();
  ArmCommand c;
  c.kind = ArmCommand::Kind::servo_jf;
  c.joints = 7;
  c.a.head<7>() = J_.transpose() * f;
  c.written_ns = rt::monotonic_ns();
  arm_.link().command(c);
}

void DvrkMtm::write(double time) {
  (void)time;
  if (!pending_ || !commanding_) return;
  pending_ = false;
  if (effort_ == MtmEffort::joint) return write_joint_effort();
  ArmCommand c;
  c.kind = ArmCommand::Kind::servo_ci;
  c.impedance = spec_;
  c.written_ns = rt::monotonic_ns();
  arm_.link().command(c);
}

}  // namespace vfreg::robot::dvrk
