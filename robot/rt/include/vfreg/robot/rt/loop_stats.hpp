#pragma once
// What each periodic loop keeps about itself: cycles run, overruns (a cycle that ended past its
// next deadline, or deadlines skipped because the thread woke too late), a lateness histogram
// (start of the cycle against its absolute deadline) and a compute-time histogram, and a
// heartbeat for the watchdog. Written by the loop's thread only; read by anyone.

#include <atomic>
#include <cstdint>
#include <string>

#include "vfreg/robot/rt/histogram.hpp"

namespace vfreg::robot::rt {

struct LoopStats {
  LoopStats(std::string name_, double rate_hz_) : name(std::move(name_)), rate_hz(rate_hz_) {}
  const std::string name;
  const double rate_hz;
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> overruns{0};        // deadlines missed
  std::atomic<std::uint64_t> overrun_events{0};  // episodes: one late wake-up may miss several
  std::atomic<std::int64_t> last_cycle_ns{0};  // CLOCK_MONOTONIC at the last cycle's start
  DurationHistogram lateness;
  DurationHistogram compute;
};

}  // namespace vfreg::robot::rt
