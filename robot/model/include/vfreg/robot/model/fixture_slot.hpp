#pragma once
// The real-time-safe hand-over of fixture snapshots: a builder thread publishes a new
// FixtureGeometry by an atomic pointer swap; each real-time reader takes the current one at the
// start of its cycle and keeps it until release() (hazard pointers: one slot per reader, so the
// reader never waits and never frees). Snapshots no reader can hold any more are freed by
// reclaim(), on the publishing side only — never on a real-time thread.

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "vfreg/robot/model/fixture_geometry.hpp"

namespace vfreg::robot {

class FixtureSlot {
 public:
  static constexpr int kMaxReaders = 4;

  // --- publishing side (not real-time; may allocate and lock)
  void publish(std::shared_ptr<const FixtureGeometry> fixture);
  // Frees the retired snapshots no reader holds; returns how many are still kept (the current
  // one included).
  std::size_t reclaim();
  std::uint64_t swaps() const { return swaps_.load(); }
  std::shared_ptr<const FixtureGeometry> current_shared() const;

  // --- real-time side: reader `r` (0 ≤ r < kMaxReaders, one thread each). RT-safe.
  const FixtureGeometry* acquire(int r);  // null until the first publish
  void release(int r) { hazard_[r].store(nullptr, std::memory_order_release); }

 private:
  std::atomic<const FixtureGeometry*> current_{nullptr};
  std::array<std::atomic<const FixtureGeometry*>, kMaxReaders> hazard_{};
  mutable std::mutex owned_mutex_;  // publishers only
  std::vector<std::shared_ptr<const FixtureGeometry>> owned_;
  std::atomic<std::uint64_t> swaps_{0};
};

}  // namespace vfreg::robot
