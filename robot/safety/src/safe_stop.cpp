#include "vfreg/robot/safety/safe_stop.hpp"

#include <chrono>
#include <thread>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::end:
      return "end";
    case StopReason::signal:
      return "signal";
    case StopReason::fault:
      return "fault";
    case StopReason::exception:
      return "exception";
  }
  return "unknown";
}

SafeStopReport safe_stop(StopReason reason, MasterArm& master, SlaveArm& slave,
                         const SafeStopOptions& o) {
  SafeStopReport r;
  r.reason = reason;
  const std::int64_t t0 = rt::monotonic_ns();
  auto seconds = [&] { return static_cast<double>(rt::monotonic_ns() - t0) * 1e-9; };
  master.read(seconds());
  slave.read(seconds());
  slave.hold();
  master.hold();
  while (true) {
    slave.write(seconds());
    master.write(seconds());
    slave.read(seconds());
    master.read(seconds());
    r.slave_holding = slave.holding();
    r.master_holding = master.holding();
    r.confirmed = r.slave_holding && r.master_holding;
    if (r.confirmed || seconds() >= o.timeout_s) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
  }
  r.seconds_to_safe = seconds();
  return r;
}

}  // namespace vfreg::robot
