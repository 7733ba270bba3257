#include "vfreg/robot/rt/watchdog.hpp"

#include <algorithm>
#include <chrono>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::rt {

Watchdog::Watchdog(std::vector<const LoopStats*> loops, FaultLatch& latch,
                   const WatchdogOptions& o, const LoopStats* baseline)
    : loops_(std::move(loops)),
      latch_(latch),
      o_(o),
      baseline_(baseline),
      window_overruns_(loops_.size(), 0) {}

Watchdog::~Watchdog() {
  stop();
}

void Watchdog::start() {
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      check(monotonic_ns());
      std::this_thread::sleep_for(std::chrono::duration<double>(o_.check_period_s));
    }
  });
}

void Watchdog::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

bool Watchdog::check(std::int64_t now) {
  bool tripped = false;
  // A loop's silence counts only while this thread runs on time: after a stall of the whole
  // machine (this thread late by half a stall limit), each loop has its full limit again to run.
  if (last_check_ns_ > 0 && now - last_check_ns_ > static_cast<std::int64_t>(o_.min_stall_s / 2 * 1e9))
    observing_since_ns_ = now;
  last_check_ns_ = now;
  const bool new_window = now - window_start_ns_ > static_cast<std::int64_t>(o_.overrun_window_s * 1e9);
  const std::uint64_t baseline_now =
      baseline_ ? baseline_->overrun_events.load(std::memory_order_relaxed) : 0;
  // The machine's own misses in this window per hertz: a loop at r Hz may have allowance·r·this more.
  const double machine_per_hz =
      baseline_ ? static_cast<double>(baseline_now - window_baseline_) / baseline_->rate_hz : 0.0;
  for (std::size_t i = 0; i < loops_.size(); ++i) {
    const LoopStats& s = *loops_[i];
    const std::int64_t last = s.last_cycle_ns.load(std::memory_order_relaxed);
    const double limit_s = std::max(o_.min_stall_s, o_.stall_periods / s.rate_hz);
    if (last > 0 && now - std::max(last, observing_since_ns_) > static_cast<std::int64_t>(limit_s * 1e9))
      tripped |= latch_.trip(FaultReason::loop_stopped, now, static_cast<int>(i));
    const std::uint64_t overruns = s.overrun_events.load(std::memory_order_relaxed);
    const double allowed = o_.max_overrun_events + o_.baseline_allowance * machine_per_hz * s.rate_hz;
    if (static_cast<double>(overruns - window_overruns_[i]) > allowed)
      tripped |= latch_.trip(FaultReason::overruns, now, static_cast<int>(i));
    if (new_window) window_overruns_[i] = overruns;
  }
  if (new_window) {
    window_start_ns_ = now;
    window_baseline_ = baseline_now;
  }
  return tripped;
}

}  // namespace vfreg::robot::rt
