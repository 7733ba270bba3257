#pragma once
// A stream's period from its own timestamps, for counting what it lost: the median of its first
// `warmup` steps, then followed slowly by the steps within half a period of it. A step past 1.5
// periods is a gap whose missing periods step() returns (those of the warm-up steps once the
// median is known). A configured period (> 0) is used as it is. Not RT: an I/O thread's.

#include <array>
#include <cstdint>

namespace vfreg::robot::net {

class PeriodEstimate {
 public:
  static constexpr int kWarmup = 50;
  explicit PeriodEstimate(double configured_s = 0.0) : period_(configured_s > 0.0 ? configured_s : 0.0),
                                                       fixed_(configured_s > 0.0) {}
  // One step between consecutive timestamps (s); returns the periods lost in it.
  std::uint64_t step(double dt_s);
  double period() const { return period_; }  // s; 0 until known

 private:
  std::uint64_t lost_in(double dt_s) const;
  double period_ = 0.0;
  bool fixed_ = false;
  std::array<double, kWarmup> warmup_{};
  int seen_ = 0;
};

}  // namespace vfreg::robot::net
