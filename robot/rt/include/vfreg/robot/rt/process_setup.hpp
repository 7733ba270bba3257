#pragma once
// Process-wide real-time set-up before the loops start (cactus-rt's App): lock all memory now and
// in future (mlockall), reserve and pre-fault some heap so the first allocations off the loops do
// not page-fault them, and say which of these the system granted. Not real-time code.

#include <cstddef>
#include <string>

namespace vfreg::robot::rt {

struct ProcessGrants {
  bool mlockall = false;
  bool heap_prefaulted = false;
  std::string mlock_error;  // why mlockall was refused, when it was
};

ProcessGrants prepare_process(std::size_t heap_reserve_bytes = 64u << 20);

}  // namespace vfreg::robot::rt
