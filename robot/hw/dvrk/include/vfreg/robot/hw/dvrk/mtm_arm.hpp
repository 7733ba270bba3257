#pragma once
// A dVRK MTM behind a console's sawSocketStreamer, as vfreg's MasterArm, in one of two forms:
// - impedance (default): reads measured_cp, measured_cv, operating_state; the virtual fixture
//   goes back as servo_ci — Algorithm 1's impedance, which the console's
//   osaCartesianImpedanceController renders at the arm's 1.5 kHz. A Cartesian wrench cannot pass
//   through the streamer (cisst has no JSON reader for it), so servo_cf takes the zero wrench
//   only (sent as zero gains) and answers not_supported to any other.
// - joint effort: reads measured_js too, and renders the fixture itself each write(): Algorithm 1
//   at the loop's rate at the pose of the MTM's DH table, sent as servo_jf = J_vᵀ·f (any force
//   through servo_cf as well; torques not_supported). For consoles without servo_ci.
// Every call but the lifecycle and not_ready_reason is RT-safe.

#include "vfreg/robot/control/mtm_kinematics.hpp"
#include "vfreg/robot/hw/dvrk/streamed_arm.hpp"
#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot::dvrk {

enum class MtmEffort { impedance, joint };

class DvrkMtm final : public MasterArm {
 public:
  explicit DvrkMtm(const StreamerLinkOptions& options, MtmEffort effort = MtmEffort::impedance,
                   const MtmKinematics& kinematics = MtmKinematics::mtm_right());

  void start() { arm_.link().start(); }
  void stop() { arm_.link().stop(); }
  std::string not_ready_reason();  // not RT, one thread beside the loops; empty when ready
  StreamerLink& link() { return arm_.link(); }

  Capabilities capabilities() const override;
  void read(double time) override;
  Pose measured_cp() const override { return measured_cp_; }
  Twist measured_cv() const override { return measured_cv_; }
  OperatingState operating_state() const override { return arm_.state(); }
  double measured_time() const override { return time_; }  // the console's; 0: stale/invalid
  void enable() override { commanding_ = true; }
  void disable() override { commanding_ = false; }
  Status servo_cf(const Wrench& wrench) override;
  Status servo_ci(const ImpedanceSpec& spec) override;
  void write(double time) override;  // sends what a servo_* accepted since the last write
  // Zero gains (servo_ci, or zero efforts with servo_jf), then the console's `hold`. Confirmed
  // once the arm's state arrived after the hold.
  Status hold() override;
  bool holding() const override;

 private:
  void write_joint_effort();
  StreamedArm arm_;
  MtmEffort effort_;
  MtmKinematics k_;
  Jacobian3x7 J_ = Jacobian3x7::Zero();  // at the last read (joint mode)
  std::int64_t kinematics_ns_ = 0;       // the measured_js J_ and the pose come from
  Wrench wrench_;                        // joint mode: a servo_cf force instead of the spec
  bool wrench_mode_ = false;
  Pose measured_cp_ = Pose::Identity();
  Twist measured_cv_;
  double time_ = 0.0;
  bool commanding_ = true, pending_ = false;  // pending_: accepted since the last write
  ImpedanceSpec spec_;
};

}  // namespace vfreg::robot::dvrk
