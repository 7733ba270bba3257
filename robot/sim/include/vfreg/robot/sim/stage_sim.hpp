#pragma once
// A simulated 3-DOF Cartesian stage (the paper's custom Cartesian robot): one mass per axis with
// viscous and Coulomb friction (stiction below a small speed), and its LLC of Fig. 5 at 1 kHz:
// servo_cv drives the motion-controlled directions through a velocity loop with mass and
// friction compensation, servo_cf applies a force along its own direction (the force-controlled
// subspace, Ω = f̂f̂ᵀ) with active damping. Positions only. RT-safe after construction.

#include <atomic>

#include "vfreg/robot/hw/slave_arm.hpp"

namespace vfreg::robot {

struct StageSimOptions {
  double rate_hz = 1000.0;
  Vec3 mass_kg = Vec3::Constant(0.8);
  Vec3 viscous_N_s_m = Vec3::Constant(3.0);
  Vec3 coulomb_N = Vec3::Constant(0.15);
  double stiction_speed_m_s = 1e-5;
  double velocity_gain_1_s = 60.0;  // LLC velocity loop: u = m·K·(v_cmd − v) + compensation
  double position_gain_1_s = 10.0;  // servo_cp: v_cmd = K·(x_goal − x), capped
  double max_speed_m_s = 0.05;
  double force_damping_N_s_m = 40.0;  // active damping along the force-controlled direction
  double max_force_N = 20.0;
  Vec3 initial = Vec3::Zero();
};

class SimStage final : public SlaveArm {
 public:
  explicit SimStage(const StageSimOptions& options = {});

  Capabilities capabilities() const override;
  void read(double time) override {
    if (!stalled_) time_ = time;
  }
  double measured_time() const override { return time_; }
  Pose measured_cp() const override;
  Twist measured_cv() const override;
  JointState measured_js() const override;
  OperatingState operating_state() const override { return state_; }
  void enable() override { state_ = OperatingState::enabled; }
  void disable() override;
  Status servo_cp(const Pose& goal) override;  // a position goal: the velocity loop drives to it
  Status servo_cv(const Twist& velocity) override;
  Status servo_cf(const Wrench& wrench) override;
  void write(double time) override { (void)time; }
  Status hold() override;  // zero velocity and force: the velocity loop brakes to a stop
  bool holding() const override { return holding_; }

  // --- simulation
  void step();
  void apply_tip_force(const Vec3& f) { external_ = f; }
  Vec3 position() const { return x_; }
  Vec3 velocity() const { return v_; }
  double dt() const { return 1.0 / o_.rate_hz; }
  // read() stops taking new data (a dead link)
  void stall(bool stalled) { stalled_.store(stalled, std::memory_order_relaxed); }

 private:
  StageSimOptions o_;
  Vec3 x_, v_ = Vec3::Zero(), v_cmd_ = Vec3::Zero(), f_cmd_ = Vec3::Zero(),
           external_ = Vec3::Zero();
  Vec3 x_goal_ = Vec3::Zero();
  bool position_mode_ = false, holding_ = false;
  std::atomic<bool> stalled_{false};  // set from another thread (tests, a dead link)
  double time_ = 0.0;
  OperatingState state_ = OperatingState::enabled;
};

}  // namespace vfreg::robot
