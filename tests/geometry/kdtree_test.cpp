#include "vfreg/geometry/kdtree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <thread>

#include "support/allocation_counter.hpp"

namespace vfreg::geometry {
namespace {

Points random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50, 50);
  Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng), u(rng);
  return p;
}

std::vector<Neighbor> brute_force(const Points& p, const Vec3& q) {
  std::vector<Neighbor> all;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    all.push_back({i, (p.row(i).transpose() - q).squaredNorm()});
  std::sort(all.begin(), all.end(), [](auto& a, auto& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
  });
  return all;
}

TEST(KdTree, MatchesBruteForce) {
  const Points p = random_points(3000, 1);
  const KdTree tree(p);
  const Points queries = random_points(200, 2);
  for (Eigen::Index k = 0; k < queries.rows(); ++k) {
    const Vec3 q = queries.row(k).transpose();
    const auto truth = brute_force(p, q);
    const Neighbor n = tree.nearest(q);
    EXPECT_EQ(n.index, truth[0].index);
    EXPECT_DOUBLE_EQ(n.distance2, truth[0].distance2);
    const auto knn = tree.knn(q, 7);
    ASSERT_EQ(knn.size(), 7u);
    for (size_t i = 0; i < 7; ++i) EXPECT_EQ(knn[i].index, truth[i].index);
    const double r = 9.0;
    const auto within = tree.within(q, r);
    const auto expected =
        std::count_if(truth.begin(), truth.end(), [&](auto& t) { return t.distance2 < r * r; });
    ASSERT_EQ(static_cast<long>(within.size()), expected);
    for (size_t i = 0; i < within.size(); ++i) EXPECT_EQ(within[i].index, truth[i].index);
  }
}

TEST(KdTree, EmptyTreeAndEdgeCases) {
  const KdTree empty(Points(0, 3));
  EXPECT_EQ(empty.nearest({0, 0, 0}).index, -1);
  EXPECT_TRUE(empty.knn({0, 0, 0}, 3).empty());
  EXPECT_TRUE(empty.within({0, 0, 0}, 1.0).empty());
  const KdTree two(Points{{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(two.knn({0, 0, 0}, 10).size(), 2u);
  EXPECT_TRUE(two.within({0, 0, 0}, 0.0).empty());
  EXPECT_TRUE(two.within({0, 0, 0}, -1.0).empty());
}

TEST(KdTree, RejectsNonFinitePoints) {
  Points p = random_points(10, 3);
  p(4, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    KdTree tree(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 4"), std::string::npos);
  }
}

TEST(KdTree, ConcurrentQueriesAgree) {
  const Points p = random_points(20000, 4);
  const KdTree tree(p);
  const Points queries = random_points(2000, 5);
  std::vector<Eigen::Index> serial(queries.rows());
  for (Eigen::Index k = 0; k < queries.rows(); ++k)
    serial[k] = tree.nearest(queries.row(k).transpose()).index;
  std::vector<std::vector<Eigen::Index>> results(4, std::vector<Eigen::Index>(queries.rows()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (Eigen::Index k = 0; k < queries.rows(); ++k)
        results[t][k] = tree.nearest(queries.row(k).transpose()).index;
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& r : results) EXPECT_EQ(r, serial);
}

TEST(KdTree, NearestAndVisitDoNotAllocate) {
  const KdTree tree(random_points(5000, 6));
  double sum = 0.0;
  testing::AllocationScope scope;
  for (int k = 0; k < 100; ++k) {
    sum += tree.nearest({k * 0.5 - 25, 0, 0}).distance2;
    tree.for_each_within({0, k * 0.5 - 25, 0}, 5.0, [&](Eigen::Index, double d2) { sum += d2; });
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace vfreg::geometry
