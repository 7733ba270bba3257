#include "vfreg/robot/rt/process_setup.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace vfreg::robot::rt {

ProcessGrants prepare_process(std::size_t heap_reserve_bytes) {
  ProcessGrants g;
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    g.mlockall = true;
  } else {
    g.mlock_error = std::strerror(errno);
  }
  // Keep freed heap instead of giving it back, and never use mmap for large blocks: the memory
  // touched here stays mapped (and locked) for the loops.
  ::mallopt(M_TRIM_THRESHOLD, -1);
  ::mallopt(M_MMAP_MAX, 0);
  if (heap_reserve_bytes > 0) {
    if (auto* p = static_cast<volatile char*>(std::malloc(heap_reserve_bytes))) {
      for (std::size_t i = 0; i < heap_reserve_bytes; i += 4096) p[i] = 0;
      std::free(const_cast<char*>(p));
      g.heap_prefaulted = true;
    }
  }
  return g;
}

}  // namespace vfreg::robot::rt
