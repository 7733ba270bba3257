#include "vfreg/robot/hw/net/stream_meter.hpp"

namespace vfreg::robot::net {

StreamMeter::StreamMeter(double stale_s) : stale_ns_(static_cast<std::int64_t>(stale_s * 1e9)) {}

void StreamMeter::tick(std::int64_t now) {
  if (window_start_ == 0) window_start_ = now;
  if (now - window_start_ >= 1'000'000'000) {
    rate_hz_.store(static_cast<double>(window_count_) * 1e9 / static_cast<double>(now - window_start_),
                   std::memory_order_relaxed);
    window_start_ = now;
    window_count_ = 0;
  }
  const std::int64_t last = last_ns_.load(std::memory_order_relaxed);
  if (stale_ns_ > 0 && last != 0 && !stale_ && now - last > stale_ns_) {
    stale_ = true;
    stale_trips_.fetch_add(1, std::memory_order_relaxed);
  }
}

void StreamMeter::accept(std::int64_t now) {
  ++window_count_;
  stale_ = false;
  last_ns_.store(now, std::memory_order_relaxed);
}

}  // namespace vfreg::robot::net
