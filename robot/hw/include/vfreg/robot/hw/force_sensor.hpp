#pragma once
// A force/torque sensor (ATI Nano17 / Gamma, or a sim): measured_cf is the wrench the environment
// applies to the probe, in the sensor's frame, with the time it was sampled. RT-safe.

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

class ForceSensor {
 public:
  virtual ~ForceSensor() = default;
  virtual double rate_hz() const = 0;
  virtual void read(double time) = 0;
  virtual StampedWrench measured_cf() const = 0;
};

}  // namespace vfreg::robot
