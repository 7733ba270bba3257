#pragma once
// The robot's fault latch: the first reason to trip it wins and stays, with the time and the
// source, until an explicit clear() (an operator's command). Any thread may trip it; tripping
// and reading are real-time safe (atomics only).

#include <atomic>
#include <cstdint>

namespace vfreg::robot::rt {

enum class FaultReason : std::uint8_t {
  none = 0,
  stale_master,   // the master's data did not change for too many cycles
  stale_slave,    // the slave's data did not change for too many cycles
  stale_sensor,   // the force sensor went silent
  overruns,       // a loop overran its deadline too often
  loop_stopped,   // a loop stopped running (seen by the watchdog)
  device_fault,   // a device reported a fault or left ENABLED
  force_limit,    // the sensed contact force passed the safety limit
  non_finite,     // a NaN or Inf in a command or a measurement the loops act on
  exception,      // a thread of the process ended in an exception
};

const char* to_string(FaultReason reason);

class FaultLatch {
 public:
  // Returns true when this call tripped it (it was clear). `source`: e.g. the loop's index.
  bool trip(FaultReason reason, std::int64_t time_ns, int source = -1);
  void clear();
  bool tripped() const { return reason_.load(std::memory_order_acquire) != 0; }
  FaultReason reason() const { return static_cast<FaultReason>(reason_.load(std::memory_order_acquire)); }
  std::int64_t time_ns() const { return time_ns_.load(std::memory_order_acquire); }
  int source() const { return source_.load(std::memory_order_acquire); }
  std::uint64_t trips() const { return trips_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint8_t> reason_{0};
  std::atomic<std::int64_t> time_ns_{0};
  std::atomic<int> source_{-1};
  std::atomic<std::uint64_t> trips_{0};
};

}  // namespace vfreg::robot::rt
