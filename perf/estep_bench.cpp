// E-step throughput: M·N pairs per second of E-step time, exact and truncated, 1 and 2 threads.
// Run: build/perf/estep_bench
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <random>

#include "vfreg/registration/estep.hpp"

namespace vfreg::registration {
namespace {

Points cloud(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Points p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) << g(rng), g(rng), 0.3 * g(rng);
  return p;
}

// Args: M = N, threads.
void BM_EStepExact(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(state.range(1)));
  const Points X = cloud(n, 1), Y = cloud(n, 2);
  EStepResult e;
  for (auto _ : state) {
    estep_exact(X, Y, 0.5, 0.1, Backend::tbb, e);
    benchmark::DoNotOptimize(e.Np);
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(n * n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.SetLabel(estep_kernel_name());
}
BENCHMARK(BM_EStepExact)
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Args({5000, 1})
    ->Args({5000, 2})
    ->Args({20000, 1})
    ->Args({20000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EStepSerial(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Points X = cloud(n, 1), Y = cloud(n, 2);
  EStepResult e;
  for (auto _ : state) estep_exact(X, Y, 0.5, 0.1, Backend::serial, e);
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(n * n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EStepSerial)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();

// Truncated at ε = 1e-9 with a small σ (late iterations): pairs kept and the equivalent exact rate.
void BM_EStepTruncated(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Points X = cloud(n, 1), Y = cloud(n, 2);
  EStepResult e;
  for (auto _ : state) estep_truncated(X, Y, 0.002, 0.1, 1e-9, Backend::tbb, e);
  state.counters["kept_pairs"] = static_cast<double>(e.pairs);
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(e.pairs) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["equivalent_pairs_per_s"] =
      benchmark::Counter(static_cast<double>(n * n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EStepTruncated)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace vfreg::registration

BENCHMARK_MAIN();
