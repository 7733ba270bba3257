#pragma once
// The safe stop that every way out of vfreg-robot passes through — a FAULT, SIGINT or SIGTERM,
// an exception, the end of a scenario, a lost device. Once the loops have stopped (the caller
// owns the devices then), it commands each device directly into its hold — the slave at its
// measured pose, the master with zero gains and then held, the stage at zero velocity and then
// held — keeps their I/O going and waits until each confirms (what it reported since the hold
// shows it) or the timeout passes. Not RT.

#include <cstdint>

#include "vfreg/robot/hw/master_arm.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"

namespace vfreg::robot {

enum class StopReason : std::uint8_t { end, signal, fault, exception };
const char* to_string(StopReason r);

struct SafeStopOptions {
  double timeout_s = 1.0;  // give up waiting for a device's confirmation after this
  double poll_s = 0.001;   // read and write the devices this often meanwhile
};

struct SafeStopReport {
  StopReason reason = StopReason::end;
  bool master_holding = false, slave_holding = false;
  bool confirmed = false;        // both confirmed within the timeout
  double seconds_to_safe = 0.0;  // from the call to both confirmations (or the timeout)
};

SafeStopReport safe_stop(StopReason reason, MasterArm& master, SlaveArm& slave,
                         const SafeStopOptions& options = {});

}  // namespace vfreg::robot
