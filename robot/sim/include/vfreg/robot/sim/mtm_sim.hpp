#pragma once
// A simulated dVRK MTM as a 3-D haptic device: a point mass with viscous damping at 1.5 kHz,
// pushed by the operator's hand and by what it renders — a servo_cf wrench, or a servo_ci
// impedance evaluated with Algorithm 1 every LLC period at the device's own state (as the dVRK's
// servo_ci does). Positions only (has_orientation = false). RT-safe after construction.

#include <atomic>

#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot {

struct MtmSimOptions {
  double rate_hz = 1500.0;
  double mass_kg = 0.25;        // apparent mass at the handle
  double damping_N_s_m = 1.0;   // joint friction seen at the handle
  double max_force_N = 10.0;    // the motors saturate
  Vec3 initial = Vec3::Zero();  // m
};

class SimMtm final : public MasterArm {
 public:
  explicit SimMtm(const MtmSimOptions& options = {});

  Capabilities capabilities() const override;
  void read(double time) override {
    if (!stalled_) time_ = time;
  }
  double measured_time() const override { return time_; }
  Pose measured_cp() const override;
  Twist measured_cv() const override;
  OperatingState operating_state() const override { return state_; }
  void enable() override { state_ = OperatingState::enabled; }
  void disable() override;
  Status servo_cf(const Wrench& wrench) override;
  Status servo_ci(const ImpedanceSpec& spec) override;
  void write(double time) override { (void)time; }
  Status hold() override;  // zero force on the hand
  bool holding() const override { return holding_; }

  // --- simulation
  void step(const Vec3& hand_force_N);               // one LLC period
  Vec3 rendered_force() const { return rendered_; }  // what the motors applied last period
  double dt() const { return 1.0 / o_.rate_hz; }
  // read() stops taking new data (a dead link)
  void stall(bool stalled) { stalled_.store(stalled, std::memory_order_relaxed); }

 private:
  MtmSimOptions o_;
  Vec3 p_, v_ = Vec3::Zero(), rendered_ = Vec3::Zero();
  bool impedance_mode_ = false, holding_ = false;
  std::atomic<bool> stalled_{false};  // set from another thread (tests, a dead link)
  double time_ = 0.0;
  OperatingState state_ = OperatingState::enabled;
  Wrench wrench_;
  ImpedanceSpec spec_;
};

}  // namespace vfreg::robot
