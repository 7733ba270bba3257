#pragma once
// The slave (dVRK PSM, the Cartesian stage, or sims of them) in CRTK terms: read → update →
// write, every call real-time safe. A backend takes the commands its Capabilities name and
// answers Status::not_supported to the others.

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

class SlaveArm {
 public:
  virtual ~SlaveArm() = default;
  virtual Capabilities capabilities() const = 0;

  virtual void read(double time) = 0;
  virtual Pose measured_cp() const = 0;   // T_base_tip (encoders: what the robot believes)
  virtual Twist measured_cv() const = 0;  // base frame
  virtual JointState measured_js() const = 0;
  virtual OperatingState operating_state() const = 0;
  // When the measured_* data were taken (s, the backend's clock); the loops see a device go
  // stale when it stops advancing. 0: no data yet (CRTK's invalid).
  virtual double measured_time() const = 0;
  // CRTK state commands. Disabled: servo_* answer not_ready and the arm holds where it is.
  virtual void enable() = 0;
  virtual void disable() = 0;

  virtual Status servo_cp(const Pose& goal) {
    (void)goal;
    return Status::not_supported;
  }
  virtual Status servo_cv(const Twist& velocity) {
    (void)velocity;
    return Status::not_supported;
  }
  virtual Status servo_jp(const JointVector& goal) {
    (void)goal;
    return Status::not_supported;
  }
  // A wrench the tip applies to the environment, base frame (force-controlled axes).
  virtual Status servo_cf(const Wrench& wrench) {
    (void)wrench;
    return Status::not_supported;
  }
  virtual void write(double time) = 0;

  // CRTK hold, the safe stop's command: stop at the measured pose and stay there (the next
  // write()s send it; a servo_* accepted afterwards ends it). RT-safe.
  virtual Status hold() = 0;
  // The device confirms the hold: what it reported since it was sent shows it holding. RT-safe.
  virtual bool holding() const = 0;
};

}  // namespace vfreg::robot
