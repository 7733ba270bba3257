#pragma once
// A dVRK MTM behind a console's sawSocketStreamer, as vfreg's MasterArm. It reads measured_cp,
// measured_cv and operating_state from the stream; the virtual fixture goes back as servo_ci —
// Algorithm 1's impedance, which the console's osaCartesianImpedanceController renders at the
// arm's 1.5 kHz. A Cartesian wrench cannot pass through the streamer (cisst has no JSON reader
// for it), so servo_cf takes the zero wrench only (sent as zero impedance gains) and answers
// not_supported to any other. Every call but the lifecycle and not_ready_reason is RT-safe.

#include "vfreg/robot/hw/dvrk/streamed_arm.hpp"
#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot::dvrk {

class DvrkMtm final : public MasterArm {
 public:
  explicit DvrkMtm(const StreamerLinkOptions& options);

  void start() { arm_.link().start(); }
  void stop() { arm_.link().stop(); }
  std::string not_ready_reason();  // not RT; empty when ready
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
  void write(double time) override;

 private:
  StreamedArm arm_;
  Pose measured_cp_ = Pose::Identity();
  Twist measured_cv_;
  double time_ = 0.0;
  bool commanding_ = true, have_command_ = false;
  ImpedanceSpec spec_;
};

}  // namespace vfreg::robot::dvrk
