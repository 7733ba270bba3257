#pragma once
// A fixed-bin histogram of durations (lateness, compute time), written by one real-time thread
// with relaxed atomics and read by any other: 1 µs bins to 1 ms, 10 µs bins to 10 ms, 1 ms bins
// to 200 ms, one overflow bin; the exact maximum is kept too. record() is real-time safe.

#include <array>
#include <atomic>
#include <cstdint>

namespace vfreg::robot::rt {

struct Percentiles {
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;  // µs
  std::uint64_t count = 0;
};

class DurationHistogram {
 public:
  static constexpr int kFine = 1000, kMid = 900, kCoarse = 190;  // bins of 1 µs, 10 µs, 1 ms
  static constexpr int kBins = kFine + kMid + kCoarse + 1;

  void record(std::int64_t ns);  // RT-safe (single writer)
  Percentiles percentiles() const;
  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  // Bin edges in µs and counts, for plots: lower edge of bin i.
  static double lower_edge_us(int bin);
  std::uint64_t bin(int i) const { return bins_[i].load(std::memory_order_relaxed); }

 private:
  static int bin_of(std::int64_t ns);
  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> max_ns_{0};
};

}  // namespace vfreg::robot::rt
