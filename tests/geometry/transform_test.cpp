#include "vfreg/geometry/transform.hpp"

#include <gtest/gtest.h>

#include <random>

namespace vfreg::geometry {
namespace {

Points random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 10.0);
  Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << g(rng), g(rng) + 5, g(rng) - 3;
  return p;
}

TEST(Similarity, AppliesInvertsAndComposes) {
  Similarity T{rotation_about({1, 2, 3}, 0.7), {4, -5, 6}, 1.3};
  const Points x = random_points(50, 1);
  const Points y = T.apply(x);
  for (int i = 0; i < 50; ++i) {
    EXPECT_TRUE(y.row(i).transpose().isApprox(1.3 * T.R * x.row(i).transpose() + T.t, 1e-12));
  }
  EXPECT_LT((T.inverse().apply(y) - x).cwiseAbs().maxCoeff(), 1e-12);
  Similarity U{rotation_about({0, 0, 1}, -0.3), {1, 1, 1}, 0.5};
  EXPECT_LT((T.compose(U).apply(x) - T.apply(U.apply(x))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-14);
  const Points n = Points::Identity(3, 3);
  EXPECT_LT((T.apply_to_normals(n).rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-14);
}

TEST(Normalization, GivesZeroMeanUnitRmsAndUndoes) {
  const Points x = random_points(200, 2);
  const Normalization n = normalization_of(x);
  const Points y = n.apply(x);
  EXPECT_LT(y.colwise().mean().norm(), 1e-12);
  EXPECT_NEAR(std::sqrt(y.rowwise().squaredNorm().mean()), 1.0, 1e-12);
  EXPECT_LT((n.undo(y) - x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(n.undo(n.apply(Vec3(1, 2, 3))).isApprox(Vec3(1, 2, 3), 1e-14));
}

TEST(Normalization, RejectsDegenerateSets) {
  EXPECT_THROW(normalization_of(Points(0, 3)), std::invalid_argument);
  EXPECT_THROW(normalization_of(Points::Ones(5, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
