// Geometry query rates: closest point on a 100k-triangle mesh, kd-tree build and queries on 100k
// points. Run: build/perf/geometry_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/primitives.hpp"

namespace vfreg::geometry {
namespace {

// 250 × 200 cells, two triangles each: 100,000 triangles over an 80 × 60 mm organ-like surface.
const TriangleMesh& organ_mesh() {
  static const TriangleMesh mesh = make_height_field(
      [](double x, double y) {
        return 12.0 * std::exp(-(x * x / 900.0 + y * y / 500.0)) + 2.0 * std::sin(x / 7.0);
      },
      {.size_x = 80, .size_y = 60, .cells_x = 250, .cells_y = 200});
  return mesh;
}

Points random_points(Eigen::Index n, unsigned seed, double half) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  Points p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) << u(rng), 0.75 * u(rng), 0.25 * u(rng) + 5.0;
  return p;
}

void BM_MeshClosestPoint(benchmark::State& state) {
  const MeshClosestPoint index(organ_mesh());
  const Points q = random_points(4096, 1, 40.0);
  Eigen::Index i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.closest(q.row(i).transpose()));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(organ_mesh().face_count());
}
BENCHMARK(BM_MeshClosestPoint);

void BM_MeshClosestPointBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(MeshClosestPoint(organ_mesh()));
  state.SetItemsProcessed(state.iterations() * organ_mesh().face_count());
}
BENCHMARK(BM_MeshClosestPointBuild)->Unit(benchmark::kMillisecond);

void BM_KdTreeBuild(benchmark::State& state) {
  const Points p = random_points(state.range(0), 2, 40.0);
  for (auto _ : state) benchmark::DoNotOptimize(KdTree(p));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_KdTreeBuild)->Arg(100'000)->Unit(benchmark::kMillisecond);

void BM_KdTreeNearest(benchmark::State& state) {
  const KdTree tree(random_points(100'000, 3, 40.0));
  const Points q = random_points(4096, 4, 40.0);
  Eigen::Index i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tree.nearest(q.row(i).transpose()));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KdTreeNearest);

void BM_KdTreeKnn(benchmark::State& state) {
  const KdTree tree(random_points(100'000, 5, 40.0));
  const Points q = random_points(4096, 6, 40.0);
  const int k = static_cast<int>(state.range(0));
  Eigen::Index i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tree.knn(q.row(i).transpose(), k));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KdTreeKnn)->Arg(10);

void BM_KdTreeRadius(benchmark::State& state) {
  const KdTree tree(random_points(100'000, 7, 40.0));
  const Points q = random_points(4096, 8, 40.0);
  Eigen::Index i = 0, found = 0;
  for (auto _ : state) {
    tree.for_each_within(q.row(i).transpose(), 2.0, [&](Eigen::Index, double) { ++found; });
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["neighbours"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_KdTreeRadius);

}  // namespace
}  // namespace vfreg::geometry

BENCHMARK_MAIN();
