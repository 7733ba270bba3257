#pragma once
// A dVRK PSM behind a console's sawSocketStreamer, as vfreg's SlaveArm. It reads measured_js
// (and the console's measured_cp, setpoint_cp, operating_state) from the stream and takes the
// PSM MLC's servo_jp, which the link sends on (Goal and Velocity: the goal's own rate as the
// feed-forward). measured_cp and measured_cv come from measured_js through the same kinematics
// the MLC inverts, so the loop is consistent whatever base frame the console adds; the console's
// own pose stays readable (console_measured_cp) to check the tool. Every call but the
// lifecycle and not_ready_reason is RT-safe.

#include "vfreg/robot/control/psm_kinematics.hpp"
#include "vfreg/robot/hw/dvrk/streamed_arm.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"

namespace vfreg::robot::dvrk {

class DvrkPsm final : public SlaveArm {
 public:
  explicit DvrkPsm(const StreamerLinkOptions& options,
                   const PsmKinematics& kinematics = PsmKinematics::large_needle_driver());

  void start() { arm_.link().start(); }
  void stop() { arm_.link().stop(); }
  std::string not_ready_reason();  // not RT, one thread beside the loops; empty when ready
  // Once ready (not RT): vfreg's forward kinematics of measured_js against the console's own
  // local/measured_cp, which its tool definition gives. Empty when they agree within
  // tolerance_m; else what is wrong, naming the instrument. `checked` false when the stream
  // carries no local/measured_cp (nothing to check against).
  std::string instrument_mismatch(double tolerance_m, bool* checked);
  StreamerLink& link() { return arm_.link(); }
  const PsmKinematics& kinematics() const { return k_; }

  Capabilities capabilities() const override;
  void read(double time) override;
  Pose measured_cp() const override { return measured_cp_; }
  Twist measured_cv() const override { return measured_cv_; }
  JointState measured_js() const override { return js_; }
  OperatingState operating_state() const override { return arm_.state(); }
  // The console's Timestamp of the measured_js in use; 0 when stale or invalid.
  double measured_time() const override { return time_; }
  Pose console_measured_cp() const { return arm_.arm().measured_cp; }
  // The console enables and homes the arm; disable() stops vfreg's commands (the arm holds).
  void enable() override { commanding_ = true; }
  void disable() override { commanding_ = false; }
  Status servo_jp(const JointVector& goal) override;
  // A Cartesian goal in the console's frame for the arm (console_measured_cp's), which the
  // console's own IK follows; the loops use servo_jp.
  Status servo_cp(const Pose& goal) override;
  void write(double time) override;  // sends what a servo_* accepted since the last write
  // servo_jp at the measured joints, then the console's `hold`. Confirmed once a measured_js
  // that arrived after the hold shows the joints still.
  Status hold() override;
  bool holding() const override;

 private:
  StreamedArm arm_;
  PsmKinematics k_;
  JointState js_;
  Pose measured_cp_ = Pose::Identity();
  Twist measured_cv_;
  double time_ = 0.0;
  std::int64_t kinematics_ns_ = 0;  // the measured_js the pose was computed from
  // pending_: a servo_* accepted since the last write; a refused one clears it and the goal, so
  // nothing stale goes out and the next goal's feed-forward starts from zero.
  bool commanding_ = true, have_goal_ = false, pending_ = false, cartesian_ = false;
  Pose goal_cp_ = Pose::Identity();
  JointVector goal_ = JointVector::Zero(), goal_velocity_ = JointVector::Zero();
  std::int64_t goal_ns_ = 0;
};

}  // namespace vfreg::robot::dvrk
