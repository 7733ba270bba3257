#include "vfreg/robot/hw/dvrk/psm_arm.hpp"

#include <cstdio>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::dvrk {

DvrkPsm::DvrkPsm(const StreamerLinkOptions& options, const PsmKinematics& kinematics)
    : arm_(options), k_(kinematics) {
  js_.count = 6;
}

std::string DvrkPsm::not_ready_reason() {
  StampedFeedback seen;
  std::string why = arm_.not_ready_reason(&seen);
  if (!why.empty()) return why;
  const ArmFeedback& a = seen.arm;
  const std::string who = arm_.link().options().name;
  if (a.measured_js_time <= 0.0) return who + ": measured_js not valid yet";
  if (a.measured_js.count != 6)
    return who + ": measured_js has " + std::to_string(a.measured_js.count) + " joints, a PSM 6";
  return {};
}

std::string DvrkPsm::instrument_mismatch(double tolerance_m, bool* checked) {
  const StampedFeedback seen = arm_.link().monitor();
  const ArmFeedback& a = seen.arm;
  *checked = a.local_measured_cp_time > 0.0 && a.measured_js_time > 0.0 && a.measured_js.count == 6;
  if (!*checked) return {};
  const Vec3 ours = k_.forward(a.measured_js.position.head<6>()).translation();
  const double off = (ours - a.local_measured_cp.translation()).norm();
  if (off <= tolerance_m) return {};
  char mm[32];
  std::snprintf(mm, sizeof mm, "%.1f mm", off * 1e3);
  return arm_.link().options().name + ": the " + k_.tool + "'s kinematics put the tip " + mm +
         " from the console's local/measured_cp: is --psm-tool the instrument mounted? (known: " +
         PsmKinematics::known_tools() + ")";
}

Capabilities DvrkPsm::capabilities() const {
  Capabilities c;
  c.rate_hz = 1500.0;  // the console's arm loop
  c.has_orientation = true;
  c.servo_jp = c.servo_cp = true;
  return c;
}

void DvrkPsm::read(double time) {
  (void)time;
  arm_.update();
  const ArmFeedback& a = arm_.arm();
  const bool valid = arm_.fresh(arm_.stamped().measured_js_ns) && a.measured_js_time > 0.0 &&
                     a.measured_js.count == 6;
  if (!valid) {
    time_ = 0.0;
    return;
  }
  time_ = a.measured_js_time;
  const std::int64_t arrived = arm_.stamped().measured_js_ns;
  if (arrived == kinematics_ns_) return;  // the LLC reads faster than the console streams
  kinematics_ns_ = arrived;
  js_ = a.measured_js;
  const Vec6 q = js_.position.head<6>();
  const Vec6 v = k_.jacobian(q, &measured_cp_) * js_.velocity.head<6>();
  measured_cv_.linear = v.head<3>();
  measured_cv_.angular = v.tail<3>();
}

Status DvrkPsm::servo_jp(const JointVector& goal) {
  const Status s = !goal.head<6>().allFinite()                 ? Status::invalid
                   : arm_.state() != OperatingState::enabled ? Status::not_ready
                                                              : Status::ok;
  if (s != Status::ok) {
    have_goal_ = pending_ = false;
    return s;
  }
  const std::int64_t t = rt::monotonic_ns();
  if (have_goal_ && t > goal_ns_) {
    goal_velocity_.head<6>() = (goal.head<6>() - goal_.head<6>()) / (static_cast<double>(t - goal_ns_) * 1e-9);
  } else {
    goal_velocity_.setZero();
  }
  goal_ = goal;
  goal_ns_ = t;
  have_goal_ = pending_ = true;
  cartesian_ = false;
  return Status::ok;
}

Status DvrkPsm::servo_cp(const Pose& goal) {
  const Status s = !goal.matrix().allFinite()                  ? Status::invalid
                   : arm_.state() != OperatingState::enabled ? Status::not_ready
                                                              : Status::ok;
  if (s != Status::ok) {
    have_goal_ = pending_ = false;
    return s;
  }
  goal_cp_ = goal;
  have_goal_ = pending_ = true;
  cartesian_ = true;
  return Status::ok;
}

Status DvrkPsm::hold() {
  ArmCommand c;  // stay at the measured joints (nothing when they are not known)
  if (time_ > 0.0) {
    c.kind = ArmCommand::Kind::servo_jp;
    c.joints = 6;
    c.a.head<6>() = js_.position.head<6>();
  }
  c.written_ns = rt::monotonic_ns();
  have_goal_ = pending_ = false;
  arm_.link().hold(c);
  return Status::ok;
}

bool DvrkPsm::holding() const {  // joints still in a measured_js a period after the hold went out
  const std::int64_t sent = arm_.link().hold_sent_ns();
  return sent > 0 && arm_.stamped().measured_js_ns > sent + arm_.link().period_ns() && time_ > 0.0 &&
         js_.velocity.head<6>().norm() < 1e-3;
}

void DvrkPsm::write(double time) {
  (void)time;
  if (!pending_ || !commanding_) return;
  pending_ = false;
  ArmCommand c;
  if (cartesian_) {
    c.kind = ArmCommand::Kind::servo_cp;
    c.pose = goal_cp_;
  } else {
    c.kind = ArmCommand::Kind::servo_jp;
    c.joints = 6;
    c.a = goal_;
    c.b = goal_velocity_;
  }
  c.written_ns = rt::monotonic_ns();
  arm_.link().command(c);
}

}  // namespace vfreg::robot::dvrk
