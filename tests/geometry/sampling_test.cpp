#include "vfreg/geometry/sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/primitives.hpp"

namespace vfreg::geometry {
namespace {

// Counts per equal-area cell of the unit sphere: 5 z-bands (Archimedes: equal heights, equal
// areas) × 8 longitude sectors.
constexpr int kCells = 40;
std::vector<int> cell_counts(const Points& p) {
  std::vector<int> counts(kCells, 0);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Vec3 u = p.row(i).normalized();
    const int band = std::min(4, static_cast<int>((u.z() + 1.0) / 0.4));
    const double phi = std::atan2(u.y(), u.x()) + std::numbers::pi;
    const int sector = std::min(7, static_cast<int>(phi / (2 * std::numbers::pi / 8)));
    ++counts[band * 8 + sector];
  }
  return counts;
}

class SphereSampling : public ::testing::TestWithParam<SamplingMethod> {};

TEST_P(SphereSampling, IsOnTheSurfaceAndUniform) {
  const TriangleMesh sphere = make_icosphere(1.0, 5);
  const int n = 16000;
  const PointSet s = sample_surface(sphere, {.count = n, .seed = 7, .method = GetParam()});
  ASSERT_EQ(s.size(), n);
  ASSERT_TRUE(s.has_normals());
  const MeshClosestPoint index(sphere);
  for (Eigen::Index i = 0; i < n; i += 13) {
    EXPECT_LT(std::abs(index.closest(s.points.row(i).transpose()).distance), 1e-12);
    EXPECT_NEAR(s.normals.row(i).norm(), 1.0, 1e-12);
    EXPECT_GT(s.normals.row(i).dot(s.points.row(i).normalized()), 0.999);
  }
  const auto counts = cell_counts(s.points);
  const double expected = static_cast<double>(n) / kCells;
  // Independent sampling: Poisson noise, 4.5 σ; even sampling: within 5 % of uniform.
  const double bound =
      GetParam() == SamplingMethod::even ? 0.05 * expected : 4.5 * std::sqrt(expected);
  for (int c = 0; c < kCells; ++c) EXPECT_NEAR(counts[c], expected, bound) << "cell " << c;
}

INSTANTIATE_TEST_SUITE_P(Methods, SphereSampling,
                         ::testing::Values(SamplingMethod::random, SamplingMethod::even));

TEST(SurfaceSampling, EvenSamplingKeepsNeighboursApart) {
  const TriangleMesh plane = make_height_field([](double, double) { return 0.0; });
  const double spacing = 1.0;
  const PointSet even = sample_surface(plane, {.spacing = spacing, .seed = 3});
  const PointSet rnd =
      sample_surface(plane, {.count = even.size(), .seed = 3, .method = SamplingMethod::random});
  // Count for a spacing: area / (√3/2 · s²), the hexagonal packing density.
  EXPECT_NEAR(even.size(), 80.0 * 60.0 / (0.5 * std::sqrt(3.0)), 1.0);
  auto min_gap = [](const Points& p) {
    const KdTree tree(p);
    double gap = 1e9;
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      gap = std::min(gap, std::sqrt(tree.knn(p.row(i).transpose(), 2)[1].distance2));
    return gap;
  };
  EXPECT_GT(min_gap(even.points), 0.5 * spacing);
  EXPECT_LT(min_gap(rnd.points), 0.1 * spacing);
}

TEST(SurfaceSampling, IsDeterministicBySeed) {
  const TriangleMesh box = make_box({3, 2, 1});
  const PointSet a = sample_surface(box, {.count = 500, .seed = 11});
  const PointSet b = sample_surface(box, {.count = 500, .seed = 11});
  const PointSet c = sample_surface(box, {.count = 500, .seed = 12});
  EXPECT_EQ(a.points, b.points);
  EXPECT_NE(a.points, c.points);
}

TEST(SurfaceSampling, RejectsBadOptions) {
  const TriangleMesh box = make_box({1, 1, 1});
  EXPECT_THROW(sample_surface(box, {}), std::invalid_argument);
  EXPECT_THROW(sample_surface(box, {.count = -5}), std::invalid_argument);
  EXPECT_THROW(sample_surface(box, {.spacing = std::nan("")}), std::invalid_argument);
  EXPECT_THROW(sample_surface(box, {.spacing = 1e-9}), std::invalid_argument);  // 6e18 points
  EXPECT_THROW(sample_surface(TriangleMesh{}, {.count = 10}), std::invalid_argument);
  TriangleMesh flat = box;
  flat.vertices.setZero();
  EXPECT_THROW(sample_surface(flat, {.count = 10}), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
