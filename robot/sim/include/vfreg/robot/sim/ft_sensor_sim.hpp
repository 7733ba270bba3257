#pragma once
// A simulated ATI F/T sensor: the true wrench plus a bias, white noise and quantization at the
// sensor's resolution, sampled at its rate, seeded. RT-safe after construction.

#include <atomic>
#include <random>

#include "vfreg/robot/hw/force_sensor.hpp"

namespace vfreg::robot {

struct FtSensorOptions {
  double rate_hz = 1000.0;
  double force_resolution_N = 1.0 / 160.0;  // Nano17 (REFERENCE.md; unverified there)
  double torque_resolution_Nm = 1.0 / 32000.0;
  double force_noise_N = 1.0 / 160.0;  // white noise, one standard deviation per axis
  double torque_noise_Nm = 1.0 / 32000.0;
  Vec3 force_bias_N = Vec3::Zero();
  Vec3 torque_bias_Nm = Vec3::Zero();
  std::uint64_t seed = 1;

  static FtSensorOptions nano17();  // SI-25-0.25
  static FtSensorOptions gamma();   // SI-130-10
};

class SimForceSensor final : public ForceSensor {
 public:
  explicit SimForceSensor(const FtSensorOptions& options = FtSensorOptions::nano17());
  double rate_hz() const override { return o_.rate_hz; }
  // The world sets what the probe really feels; read() samples it.
  void set_true_wrench(const Wrench& w) { truth_ = w; }
  void read(double time) override;
  StampedWrench measured_cf() const override { return measured_; }
  // read() stops sampling (a silent sensor)
  void stall(bool stalled) { stalled_.store(stalled, std::memory_order_relaxed); }

 private:
  FtSensorOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Wrench truth_;
  StampedWrench measured_;
  std::atomic<bool> stalled_{false};  // set from another thread (tests, a dead link)
};

}  // namespace vfreg::robot
