#include "vfreg/robot/model/fixture_slot.hpp"

#include <algorithm>
#include <stdexcept>

namespace vfreg::robot {

void FixtureSlot::publish(std::shared_ptr<const FixtureGeometry> fixture) {
  if (!fixture) throw std::invalid_argument("FixtureSlot::publish: null fixture");
  {
    std::lock_guard<std::mutex> lock(owned_mutex_);
    owned_.push_back(fixture);
    current_.exchange(fixture.get(), std::memory_order_seq_cst);
  }
  swaps_.fetch_add(1);
  reclaim();
}

std::size_t FixtureSlot::reclaim() {
  std::lock_guard<std::mutex> lock(owned_mutex_);
  const FixtureGeometry* current = current_.load(std::memory_order_seq_cst);
  auto held = [&](const FixtureGeometry* p) {
    if (p == current) return true;
    for (const auto& h : hazard_)
      if (h.load(std::memory_order_seq_cst) == p) return true;
    return false;
  };
  owned_.erase(std::remove_if(owned_.begin(), owned_.end(),
                              [&](const auto& f) { return !held(f.get()); }),
               owned_.end());
  return owned_.size();
}

std::shared_ptr<const FixtureGeometry> FixtureSlot::current_shared() const {
  std::lock_guard<std::mutex> lock(owned_mutex_);
  const FixtureGeometry* current = current_.load();
  for (const auto& f : owned_)
    if (f.get() == current) return f;
  return nullptr;
}

const FixtureGeometry* FixtureSlot::acquire(int r) {
  // Announce, then check that what was announced is still current: a publisher that swapped in
  // between either sees the announcement when it scans, or this loop sees its new pointer.
  const FixtureGeometry* p = current_.load(std::memory_order_seq_cst);
  for (;;) {
    hazard_[r].store(p, std::memory_order_seq_cst);
    const FixtureGeometry* q = current_.load(std::memory_order_seq_cst);
    if (q == p) return p;
    p = q;
  }
}

}  // namespace vfreg::robot
