#include "vfreg/robot/hw/dvrk/streamed_arm.hpp"

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::dvrk {

bool StreamedArm::fresh(std::int64_t ns) const {
  return ns != 0 && rt::monotonic_ns() - ns <= static_cast<std::int64_t>(link_.options().stale_s * 1e9);
}

OperatingState StreamedArm::state() const {
  const ArmFeedback& a = fb_.arm;
  if (!a.state_known) return OperatingState::disabled;
  if (a.state == OperatingState::enabled && !a.homed) return OperatingState::disabled;
  return a.state;
}

std::string StreamedArm::not_ready_reason(StampedFeedback* seen) {
  const StampedFeedback m = link_.monitor();
  if (seen) *seen = m;
  const std::string who = link_.options().name + " (" + link_.options().flag + " " +
                          link_.options().listen + ")";
  if (m.received_ns == 0) return who + ": nothing from the console's streamer yet";
  if (!fresh(m.received_ns)) return who + ": the stream went quiet";
  const ArmFeedback& a = m.arm;
  if (!a.state_known) return who + ": no operating_state in the stream yet";
  if (a.state != OperatingState::enabled) return who + ": state " + std::string(a.state_name()) + ", not ENABLED";
  if (!a.homed) return who + ": ENABLED but not homed";
  return {};
}

}  // namespace vfreg::robot::dvrk
