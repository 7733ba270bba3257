#pragma once
// The master (dVRK MTM, or a sim of it) in CRTK terms. Every loop is read → update → write:
// read() takes the latest state from the device, the measured_* accessors return it, servo_*
// store a command, write() sends it. All of these are real-time safe in every backend: no
// allocation, lock, blocking call or throw.

#include <limits>

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

// The impedance specification of Algorithm 1: a compliance frame F_c = [R_c, p_c] in the master
// base frame and per-axis gains for the positive and negative side of each error component.
struct ImpedanceSpec {
  bool enabled = false;
  Mat3 R_c = Mat3::Identity();                      // axes of {C} in the base frame
  Vec3 p_c = Vec3::Zero();                          // origin of {C}, m
  Vec3 k_pos = Vec3::Zero(), k_neg = Vec3::Zero();  // stiffness, N/m
  Vec3 b_pos = Vec3::Zero(), b_neg = Vec3::Zero();  // damping, N·s/m
  Vec3 a_pos = Vec3::Zero(), a_neg = Vec3::Zero();  // force bias, N
  // The rendered force's norm is capped here (the supervisor's master force limit), N.
  double max_force_N = std::numeric_limits<double>::infinity();
};

class MasterArm {
 public:
  virtual ~MasterArm() = default;
  virtual Capabilities capabilities() const = 0;

  virtual void read(double time) = 0;     // RT-safe
  virtual Pose measured_cp() const = 0;   // T_base_tip
  virtual Twist measured_cv() const = 0;  // in the base frame
  virtual OperatingState operating_state() const = 0;
  // When the measured_* data were taken (s, the backend's clock); the loops see a device go
  // stale when it stops advancing. 0: no data yet (CRTK's invalid).
  virtual double measured_time() const = 0;
  // CRTK state commands. Disabled: servo_* answer not_ready and nothing is rendered.
  virtual void enable() = 0;
  virtual void disable() = 0;

  // A wrench on the operator's hand, base frame. RT-safe.
  virtual Status servo_cf(const Wrench& wrench) = 0;
  // An impedance to render at the device's own (faster) rate: Algorithm 1 each low-level cycle.
  virtual Status servo_ci(const ImpedanceSpec& spec) = 0;
  virtual void write(double time) = 0;  // RT-safe

  // The safe stop's command: zero force on the hand (zero gains), then the device's own hold
  // (the next write()s send them; a servo_* accepted afterwards ends it). RT-safe.
  virtual Status hold() = 0;
  // The device confirms it: what it reported since the hold was sent shows it. RT-safe.
  virtual bool holding() const = 0;
};

}  // namespace vfreg::robot
