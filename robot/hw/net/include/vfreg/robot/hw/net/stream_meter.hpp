#pragma once
// A stream's health as its receive thread sees it: the datagrams it used a second (over
// one-second windows), when it last used one, and the times the stream went quiet for longer
// than stale_s. The receive thread calls tick() on every wake, datagram or not, and accept() for
// each datagram it uses; any thread reads. Shared by the hardware backends' receive threads.

#include <atomic>
#include <cstdint>

namespace vfreg::robot::net {

class StreamMeter {
 public:
  explicit StreamMeter(double stale_s = 0.0);  // 0: no silence tracking

  void tick(std::int64_t now_ns);    // receive thread
  void accept(std::int64_t now_ns);  // receive thread

  double rate_hz() const { return rate_hz_.load(std::memory_order_relaxed); }
  std::uint64_t stale_trips() const { return stale_trips_.load(std::memory_order_relaxed); }
  std::int64_t last_ns() const { return last_ns_.load(std::memory_order_relaxed); }  // 0: none yet

 private:
  std::int64_t stale_ns_;
  std::int64_t window_start_ = 0;  // receive thread's own
  std::uint64_t window_count_ = 0;
  bool stale_ = false;
  std::atomic<double> rate_hz_{0.0};
  std::atomic<std::uint64_t> stale_trips_{0};
  std::atomic<std::int64_t> last_ns_{0};
};

}  // namespace vfreg::robot::net
