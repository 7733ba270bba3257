#pragma once
// Internal: a loop over [0, count) in chunks of `grain`, on TBB's threads unless the backend is
// serial (or there is one chunk). The chunks are fixed by count and grain (a simple partitioner),
// so what a body sums per chunk does not depend on the thread count.
//
// In a ThreadSanitizer build the loop runs inline, as the serial backend does. Debian's TBB is not
// instrumented, so TSan cannot see it hand a task to a worker: every task would be a race report
// that tests/tsan.supp drops, and TSan's bookkeeping of the dropped reports grows with each one
// (a watch test spent 98 % of its time in it, and both ran past 300 s). The parallel loops are
// checked instead by the tests that compare the serial and TBB backends in the other builds.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>

#include "vfreg/registration/options.hpp"

namespace vfreg::registration::detail {

#if defined(__SANITIZE_THREAD__)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

// body(begin, end) for each chunk.
template <class Body>
void for_each_range(Backend backend, Eigen::Index count, Eigen::Index grain, Body&& body) {
  if (backend == Backend::serial || count <= grain || kThreadSanitizer) {
    body(Eigen::Index{0}, count);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, count, grain),
      [&](const tbb::blocked_range<Eigen::Index>& r) { body(r.begin(), r.end()); },
      tbb::simple_partitioner());
}

}  // namespace vfreg::registration::detail
