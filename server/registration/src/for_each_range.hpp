#pragma once
// Internal: a loop over [0, count) in chunks of `grain`, on TBB's threads unless the backend is
// serial (or there is one chunk). The chunks are fixed by count and grain (a simple partitioner),
// so what a body sums per chunk does not depend on the thread count.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>

#include "vfreg/registration/options.hpp"

namespace vfreg::registration::detail {

// body(begin, end) for each chunk.
template <class Body>
void for_each_range(Backend backend, Eigen::Index count, Eigen::Index grain, Body&& body) {
  if (backend == Backend::serial || count <= grain) {
    body(Eigen::Index{0}, count);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, count, grain),
      [&](const tbb::blocked_range<Eigen::Index>& r) { body(r.begin(), r.end()); },
      tbb::simple_partitioner());
}

}  // namespace vfreg::registration::detail
