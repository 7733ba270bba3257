#pragma once
// Marks the running thread as inside a control cycle, so that the allocation and lock hooks
// (alloc_hooks.cpp, linked into vfreg-robot and the real-time tests) count what a cycle calls.
// Without the hooks nothing is counted and hooks_installed() is false (sanitizer builds, whose
// runtimes own malloc).

#include <cstdint>

namespace vfreg::robot::rt {

struct CycleCounts {
  std::uint64_t allocations = 0;  // malloc, calloc, realloc, memalign family, operator new
  std::uint64_t locks = 0;        // pthread mutex / rwlock / spin lock calls
};

bool in_cycle();
void set_in_cycle(bool inside);
CycleCounts cycle_counts();  // over all threads since the start
bool hooks_installed();

// Called by the hooks only.
void count_allocation();
void count_lock();

class CycleScope {  // RAII: the enclosed code counts as cycle code
 public:
  CycleScope() { set_in_cycle(true); }
  ~CycleScope() { set_in_cycle(false); }
  CycleScope(const CycleScope&) = delete;
  CycleScope& operator=(const CycleScope&) = delete;
};

}  // namespace vfreg::robot::rt
