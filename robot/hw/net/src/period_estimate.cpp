#include "vfreg/robot/hw/net/period_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace vfreg::robot::net {

std::uint64_t PeriodEstimate::lost_in(double dt) const {
  if (!(period_ > 0.0) || dt <= 1.5 * period_) return 0;
  return static_cast<std::uint64_t>(std::lround(dt / period_)) - 1;
}

std::uint64_t PeriodEstimate::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return 0;
  if (fixed_) return lost_in(dt);
  if (seen_ < kWarmup) {
    warmup_[static_cast<std::size_t>(seen_++)] = dt;
    if (seen_ < kWarmup) return 0;
    std::array<double, kWarmup> sorted = warmup_;
    std::nth_element(sorted.begin(), sorted.begin() + kWarmup / 2, sorted.end());
    period_ = sorted[kWarmup / 2];
    std::uint64_t lost = 0;
    for (double d : warmup_) lost += lost_in(d);
    return lost;
  }
  if (std::abs(dt - period_) < 0.5 * period_) period_ += 0.01 * (dt - period_);
  return lost_in(dt);
}

}  // namespace vfreg::robot::net
