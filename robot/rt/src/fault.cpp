#include "vfreg/robot/rt/fault.hpp"

namespace vfreg::robot::rt {

const char* to_string(FaultReason r) {
  switch (r) {
    case FaultReason::none:
      return "none";
    case FaultReason::stale_master:
      return "stale_master";
    case FaultReason::stale_slave:
      return "stale_slave";
    case FaultReason::stale_sensor:
      return "stale_sensor";
    case FaultReason::overruns:
      return "overruns";
    case FaultReason::loop_stopped:
      return "loop_stopped";
    case FaultReason::device_fault:
      return "device_fault";
    case FaultReason::force_limit:
      return "force_limit";
    case FaultReason::non_finite:
      return "non_finite";
    case FaultReason::exception:
      return "exception";
  }
  return "unknown";
}

bool FaultLatch::trip(FaultReason reason, std::int64_t time_ns, int source) {
  std::uint8_t expected = 0;
  if (!reason_.compare_exchange_strong(expected, static_cast<std::uint8_t>(reason),
                                       std::memory_order_acq_rel))
    return false;
  time_ns_.store(time_ns, std::memory_order_release);
  source_.store(source, std::memory_order_release);
  trips_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void FaultLatch::clear() {
  source_.store(-1);
  time_ns_.store(0);
  reason_.store(0, std::memory_order_release);
}

}  // namespace vfreg::robot::rt
