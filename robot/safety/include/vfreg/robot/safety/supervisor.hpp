#pragma once
// The supervisor: the one place that decides what "safe" means for the robot process, between
// TeleOp and the devices (libfranka's reflexes, the dVRK console's watchdogs). In the cycles it
// checks each value where it enters — the sensed force as the contact loop reads it (above the
// force limit: FAULT force_limit, within the 1 kHz cycle that saw it), every command TeleOp made
// before it reaches a device (a NaN or Inf anywhere: FAULT non_finite, and the command becomes
// a hold at the measured position) — and caps the force rendered to the surgeon's hand. Off the
// cycles it says which behaviours the rig may run: one that closes a loop on force needs a force
// sensor. The safe stop itself is safe_stop.hpp. The cycle methods are RT-safe (arithmetic and
// atomics only); the rest is not.

#include <cstdint>

#include "vfreg/robot/rt/fault.hpp"
#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot {

struct SafetyOptions {
  double force_limit_N = 3.0;         // sensed contact force past this: FAULT (paper: 0.7 N held)
  double master_force_limit_N = 4.0;  // the force rendered to the hand is capped here
  bool has_force_sensor = true;       // false: the behaviours that close a loop on force refused
};

// VF teleoperation (the hybrid law presses along the model normal) and scanning.
bool closes_loop_on_force(Behavior b);

class Supervisor {
 public:
  Supervisor(const SafetyOptions& options, rt::FaultLatch& latch);

  // RT: the sensed force (any frame, N) as the loops take it. Returns false when it tripped.
  bool check_force(const Vec3& force_N, std::int64_t now_ns);
  // RT: TeleOp's commands on their way to the devices. A non-finite value anywhere trips
  // non_finite and turns both into the safe ones (zero master force, the slave holding where
  // it is measured); the master's spec is scaled so that what it renders at the master's
  // state stays within the limit, and capped there at the device's own rate (max_force_N).
  void gate(MasterCommand& master, const MasterState& master_state, SlaveCommand& slave,
            const SlaveState& slave_state, std::int64_t now_ns);
  // Whether the rig may run `b`, and why not (empty when it may).
  bool allows(Behavior b) const { return refusal(b) == nullptr; }
  const char* refusal(Behavior b) const;
  const SafetyOptions& options() const { return o_; }

 private:
  SafetyOptions o_;
  rt::FaultLatch& latch_;
};

}  // namespace vfreg::robot
