#include "vfreg/robot/rt/cycle_guard.hpp"

#include <atomic>

namespace vfreg::robot::rt {
namespace {
thread_local bool t_in_cycle = false;
std::atomic<std::uint64_t> g_allocations{0}, g_locks{0};
}  // namespace

// Defined weak here; alloc_hooks.cpp defines the strong one when it is linked.
__attribute__((weak)) bool hooks_installed() {
  return false;
}

bool in_cycle() {
  return t_in_cycle;
}
void set_in_cycle(bool inside) {
  t_in_cycle = inside;
}
CycleCounts cycle_counts() {
  return {g_allocations.load(std::memory_order_relaxed), g_locks.load(std::memory_order_relaxed)};
}
void count_allocation() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void count_lock() {
  g_locks.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace vfreg::robot::rt
