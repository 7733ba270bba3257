#pragma once
// The watchdog: a plain (non-real-time) thread that looks at every loop's heartbeat and overrun
// count each few milliseconds, and trips the fault latch when a loop has not run for
// `stall_periods` of its periods (it stopped, or its thread is starved; silence while this thread
// itself was stalled — the whole machine was — does not count) or overran more than
// `max_overrun_events` times within `overrun_window_s` — beyond what the machine misses on its own:
// given the bare baseline loop (a thread that does nothing but sleep to its deadlines), a loop is
// allowed `baseline_allowance` times the baseline's episodes in the same window, scaled to its
// rate, on top. A hypervisor's stalls and timer slack hit the baseline as much as any loop; on a
// real-time kernel the baseline misses nothing and the limit is `max_overrun_events` alone. The
// loops check their own devices' freshness (they see every cycle); this thread catches what a loop
// cannot report about itself.

#include <atomic>
#include <thread>
#include <vector>

#include "vfreg/robot/rt/fault.hpp"
#include "vfreg/robot/rt/loop_stats.hpp"

namespace vfreg::robot::rt {

struct WatchdogOptions {
  double check_period_s = 0.005;
  double stall_periods = 50.0;     // a 500 Hz loop silent for 100 ms trips it
  double min_stall_s = 0.150;      // never less than this (the VM stalls 50–80 ms on its own)
  // Overrun episodes tolerated within the window. An episode: a cycle that ended past its next
  // deadline, or one late wake-up that missed deadlines (a VM stall misses dozens at once and is
  // one episode; the baseline loop sees the same ones).
  int max_overrun_events = 100;  // a loop that overruns every cycle makes 500 a second
  double overrun_window_s = 1.0;
  double baseline_allowance = 2.0;  // the baseline's episodes (rate-scaled) a loop may have on top
};

class Watchdog {
 public:
  // `baseline`: the bare loop's stats, or null (then the limit is absolute).
  Watchdog(std::vector<const LoopStats*> loops, FaultLatch& latch, const WatchdogOptions& o = {},
           const LoopStats* baseline = nullptr);
  ~Watchdog();  // stops
  void start();
  void stop();
  // One check at `now_ns` (the thread calls it; tests may too). Returns true if it tripped.
  bool check(std::int64_t now_ns);

 private:
  std::vector<const LoopStats*> loops_;
  FaultLatch& latch_;
  WatchdogOptions o_;
  const LoopStats* baseline_;
  std::vector<std::uint64_t> window_overruns_;
  std::uint64_t window_baseline_ = 0;
  std::int64_t window_start_ns_ = 0;
  std::int64_t last_check_ns_ = 0;
  std::int64_t observing_since_ns_ = 0;  // since the last check that found this thread late
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vfreg::robot::rt
