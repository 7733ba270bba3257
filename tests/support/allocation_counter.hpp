#pragma once
// Counts heap allocations made by the current thread while a scope is active, to prove that
// real-time code paths allocate nothing. Link tests/support/allocation_counter.cpp, which replaces
// the global operator new.

#include <cstddef>

namespace vfreg::testing {

// Allocations by this thread since the counter was last reset.
std::size_t allocations();
void reset_allocations();

// RAII: resets on entry; count() reads the allocations made since.
class AllocationScope {
 public:
  AllocationScope() { reset_allocations(); }
  std::size_t count() const { return allocations(); }
};

}  // namespace vfreg::testing
