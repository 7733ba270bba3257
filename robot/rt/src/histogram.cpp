#include "vfreg/robot/rt/histogram.hpp"

#include <algorithm>

namespace vfreg::robot::rt {

int DurationHistogram::bin_of(std::int64_t ns) {
  const std::int64_t us = std::max<std::int64_t>(0, ns) / 1000;
  if (us < kFine) return static_cast<int>(us);
  if (us < 10'000) return kFine + static_cast<int>((us - kFine) / 10);
  if (us < 200'000) return kFine + kMid + static_cast<int>((us - 10'000) / 1000);
  return kBins - 1;
}

double DurationHistogram::lower_edge_us(int b) {
  if (b < kFine) return b;
  if (b < kFine + kMid) return kFine + 10.0 * (b - kFine);
  if (b < kBins - 1) return 10'000.0 + 1000.0 * (b - kFine - kMid);
  return 200'000.0;
}

void DurationHistogram::record(std::int64_t ns) {
  bins_[bin_of(ns)].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
}

Percentiles DurationHistogram::percentiles() const {
  Percentiles p;
  std::array<std::uint64_t, kBins> snapshot;
  for (int i = 0; i < kBins; ++i) {
    snapshot[i] = bins_[i].load(std::memory_order_relaxed);
    p.count += snapshot[i];
  }
  p.max = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1000.0;
  if (p.count == 0) return p;
  auto at = [&](double q) {  // the upper edge of the bin holding the q-quantile
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(p.count - 1)) + 1;
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += snapshot[i];
      if (seen >= rank) return std::min(p.max, i + 1 < kBins ? lower_edge_us(i + 1) : p.max);
    }
    return p.max;
  };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  return p;
}

}  // namespace vfreg::robot::rt
