#pragma once
// A simulated dVRK PSM: the large needle driver's kinematics (modified DH, RCM at the origin), a
// 1 kHz joint-level LLC tracking servo_jp with velocity and acceleration limits, joint limits, and
// an optional lateral compliance of the long shaft. Goals that arrive slower than the LLC (the MLC
// at 500 Hz) are interpolated: the setpoint moves toward each at the rate the goals move.
// Also: the tip deflects by F⊥/k under the contact
// force, which the encoders (measured_cp) do not see — the error source the paper blames in
// section 5. step() advances it one LLC period. RT-safe after construction.

#include <atomic>

#include "vfreg/robot/control/psm_kinematics.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"

namespace vfreg::robot {

struct PsmSimOptions {
  double rate_hz = 1000.0;
  double position_gain_1_s = 150.0;  // LLC: q̇ = K·(q_goal − q) + feed-forward
  Vec6 max_velocity = (Vec6() << 1.5, 1.5, 0.2, 3.0, 3.0, 3.0).finished();  // rad/s, m/s
  Vec6 max_acceleration = (Vec6() << 20, 20, 4, 40, 40, 40).finished();     // rad/s², m/s²
  double lateral_stiffness_N_m = 0.0;  // 0: rigid; e.g. 2000 for a slender shaft
  Vec6 initial = (Vec6() << 0.0, 0.0, 0.12, 0.0, 0.0, 0.0).finished();
};

class SimPsm final : public SlaveArm {
 public:
  explicit SimPsm(const PsmSimOptions& options = {},
                  const PsmKinematics& kinematics = PsmKinematics::large_needle_driver());

  Capabilities capabilities() const override;
  void read(double time) override;
  double measured_time() const override { return time_; }
  Pose measured_cp() const override { return measured_cp_; }
  Twist measured_cv() const override { return measured_cv_; }
  JointState measured_js() const override;
  OperatingState operating_state() const override { return state_; }
  void enable() override { state_ = OperatingState::enabled; }
  void disable() override;
  Status servo_jp(const JointVector& goal) override;
  void write(double time) override { (void)time; }
  Status hold() override;  // the LLC holds the joints where they are
  bool holding() const override { return holding_; }

  // --- simulation
  void step();                                             // one LLC period
  void apply_tip_force(const Vec3& f) { tip_force_ = f; }  // from the environment, base frame
  Vec3 true_tip() const;                                   // with the shaft's deflection
  Vec3 true_tip_velocity() const { return velocity_.linear; }
  const PsmKinematics& kinematics() const { return k_; }
  const Vec6& q() const { return q_; }
  double dt() const { return 1.0 / o_.rate_hz; }
  // read() stops taking new data (a dead link)
  void stall(bool stalled) { stalled_.store(stalled, std::memory_order_relaxed); }

 private:
  PsmSimOptions o_;
  PsmKinematics k_;
  Vec6 q_, q_dot_ = Vec6::Zero(), goal_;
  Vec6 setpoint_;                      // the LLC's own setpoint, moving toward goal_
  Vec6 goal_velocity_ = Vec6::Zero();  // goal change per second, from the goals' spacing
  int steps_since_goal_ = 1;
  std::atomic<bool> stalled_{false};  // set from another thread (tests, a dead link)
  double time_ = 0.0;
  Vec3 tip_force_ = Vec3::Zero();
  OperatingState state_ = OperatingState::enabled;
  bool holding_ = false;
  Pose pose_ = Pose::Identity();  // FK(q_), kept with q_ (one kinematics pass per step)
  Twist velocity_;                // J(q_)·q̇
  Pose measured_cp_ = Pose::Identity();
  Twist measured_cv_;
  void update_kinematics();
};

}  // namespace vfreg::robot
