#include "vfreg/robot/hw/dvrk/mtm_arm.hpp"

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::dvrk {

DvrkMtm::DvrkMtm(const StreamerLinkOptions& options) : arm_(options) {}

std::string DvrkMtm::not_ready_reason() {
  std::string why = arm_.not_ready_reason();
  if (!why.empty()) return why;
  if (arm_.arm().measured_cp_time <= 0.0) return arm_.link().options().name + ": measured_cp not valid yet";
  return {};
}

Capabilities DvrkMtm::capabilities() const {
  Capabilities c;
  c.rate_hz = 1500.0;
  c.has_orientation = true;
  c.servo_cf = true;  // the zero wrench only
  c.servo_ci = true;
  return c;
}

void DvrkMtm::read(double time) {
  (void)time;
  arm_.update();
  const ArmFeedback& a = arm_.arm();
  if (!arm_.fresh(arm_.stamped().measured_cp_ns) || a.measured_cp_time <= 0.0) {
    time_ = 0.0;
    return;
  }
  measured_cp_ = a.measured_cp;
  measured_cv_ = a.measured_cv_time > 0.0 ? a.measured_cv : Twist{};
  time_ = a.measured_cp_time;
}

Status DvrkMtm::servo_cf(const Wrench& w) {
  if (!w.force.allFinite() || !w.torque.allFinite()) return Status::invalid;
  if (!w.force.isZero(0.0) || !w.torque.isZero(0.0)) return Status::not_supported;
  if (arm_.state() != OperatingState::enabled) return Status::not_ready;
  spec_ = ImpedanceSpec{};  // disabled: zero gains
  have_command_ = true;
  return Status::ok;
}

Status DvrkMtm::servo_ci(const ImpedanceSpec& s) {
  if (!s.R_c.allFinite() || !s.p_c.allFinite() || !s.k_pos.allFinite() || !s.k_neg.allFinite() ||
      !s.b_pos.allFinite() || !s.b_neg.allFinite() || !s.a_pos.allFinite() || !s.a_neg.allFinite())
    return Status::invalid;
  if (arm_.state() != OperatingState::enabled) return Status::not_ready;
  spec_ = s;
  have_command_ = true;
  return Status::ok;
}

void DvrkMtm::write(double time) {
  (void)time;
  if (!have_command_ || !commanding_) return;
  ArmCommand c;
  c.kind = ArmCommand::Kind::servo_ci;
  c.impedance = spec_;
  c.written_ns = rt::monotonic_ns();
  arm_.link().command(c);
}

}  // namespace vfreg::robot::dvrk
