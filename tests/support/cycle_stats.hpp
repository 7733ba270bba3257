#pragma once
// What a test of vfreg-robot checks in its --stats: no allocation and no lock in any control
// cycle, and how many cycles a loop ran. The interposer counts only where it is linked: not in
// sanitizer builds, whose runtimes own malloc (there the stats say null). Needs
// VFREG_CYCLE_HOOKS defined 0 or 1.

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace vfreg::testing {

inline void expect_no_allocation_or_lock_in_cycles(const nlohmann::json& stats) {
#if VFREG_CYCLE_HOOKS
  EXPECT_EQ(stats["allocations_in_cycles"].get<long>(), 0);
  EXPECT_EQ(stats["locks_in_cycles"].get<long>(), 0);
#else
  EXPECT_TRUE(stats["allocations_in_cycles"].is_null());
  EXPECT_TRUE(stats["locks_in_cycles"].is_null());
#endif
}

// The cycles the loop named `loop` ran (its "loops" entry). A missing loop is a failure, and
// NaN, so that no comparison with it passes.
inline double loop_cycles(const nlohmann::json& stats, const std::string& loop) {
  for (const auto& l : stats["loops"])
    if (l["name"] == loop) return l["cycles"].get<double>();
  ADD_FAILURE() << "no loop named " << loop << " in the stats";
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace vfreg::testing
