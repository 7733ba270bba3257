#pragma once
// A latest-value buffer between two threads (one writer, one reader): a triple buffer whose slot
// indices move by atomic exchange, so neither side ever blocks or waits and the reader always
// gets a whole value — the newest one written, or the one it had when nothing new came
// (realtime_tools' RealtimeBuffer contract, without its mutex). Real-time safe on both sides.

#include <array>
#include <atomic>
#include <cstdint>

namespace vfreg::robot::rt {

template <class T>
class LatestValue {
 public:
  explicit LatestValue(const T& initial = T{}) { slots_.fill(initial); }

  // Writer side. RT-safe.
  void write(const T& value) {
    slots_[back_] = value;
    // Publish the back slot; the middle slot it displaces becomes the writer's next back slot.
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }

  // Reader side. RT-safe. Returns true when the value is new since the last read.
  bool read(T& out) {
    bool fresh = false;
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
      fresh = true;
    }
    out = slots_[front_];
    return fresh;
  }
  T read() {
    T out;
    read(out);
    return out;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_;
  std::uint8_t back_ = 0;                 // writer's own slot
  std::atomic<std::uint8_t> middle_{1};   // the hand-over slot, with the fresh bit
  std::uint8_t front_ = 2;                // reader's own slot
};

}  // namespace vfreg::robot::rt
