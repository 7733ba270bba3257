// Normals estimated from bare points: against the analytic normals of a sphere, a plane and a
// cylinder (random samples, with and without noise), oriented one way across the whole set.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vfreg/geometry/normals.hpp"

namespace vfreg::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Shape {
  Points points, truth;  // truth: the outward (or +z) unit normal at each point
};

Shape sphere(int n, double r, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Shape s{Points(n, 3), Points(n, 3)};
  for (int i = 0; i < n; ++i) {
    const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
    s.truth.row(i) = d.transpose();
    s.points.row(i) = (d * r + noise * Vec3(g(rng), g(rng), g(rng))).transpose() +
                      Eigen::RowVector3d(5, -3, 2);
  }
  return s;
}

Shape plane(int n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::normal_distribution<double> g(0.0, noise);
  Shape s{Points(n, 3), Points(n, 3)};
  const Vec3 nz = Vec3(0.2, -0.1, 1.0).normalized();
  const Vec3 a = nz.unitOrthogonal(), b = nz.cross(a);
  for (int i = 0; i < n; ++i) {
    s.points.row(i) = (u(rng) * a + u(rng) * b + g(rng) * nz).transpose();
    s.truth.row(i) = nz.transpose();
  }
  return s;
}

Shape cylinder(int n, double r, double len, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(0.0, 2 * kPi), h(-len / 2, len / 2);
  Shape s{Points(n, 3), Points(n, 3)};
  for (int i = 0; i < n; ++i) {
    const double a = ang(rng);
    s.points.row(i) << r * std::cos(a), r * std::sin(a), h(rng);
    s.truth.row(i) << std::cos(a), std::sin(a), 0.0;
  }
  return s;
}

// Share of points whose estimate is within `deg` of the truth, signed (orientation included).
double share_within(const Points& got, const Points& truth, double deg) {
  int ok = 0;
  for (Eigen::Index i = 0; i < got.rows(); ++i)
    ok += got.row(i).dot(truth.row(i)) > std::cos(deg * kPi / 180.0);
  return static_cast<double>(ok) / static_cast<double>(got.rows());
}

TEST(EstimateNormals, SphereOutwardEverywhere) {
  const Shape s = sphere(3000, 20.0, 0.0, 1);
  const Points n = estimate_normals(s.points);
  ASSERT_EQ(n.rows(), s.points.rows());
  EXPECT_NEAR(n.rowwise().norm().minCoeff(), 1.0, 1e-12);
  EXPECT_EQ(share_within(n, s.truth, 5.0), 1.0);
}

TEST(EstimateNormals, NoisySphereStillOrientedOneWay) {
  const Shape s = sphere(3000, 20.0, 0.2, 2);
  const Points n = estimate_normals(s.points);
  EXPECT_GT(share_within(n, s.truth, 20.0), 0.97);
  EXPECT_EQ(share_within(n, s.truth, 90.0), 1.0);  // not one point flipped
}

TEST(EstimateNormals, PlaneFacesTheRequestedSide) {
  const Shape s = plane(2000, 0.05, 3);
  NormalOptions o;
  o.toward = -Vec3::UnitZ();
  const Points down = estimate_normals(s.points, o);
  EXPECT_EQ(share_within(down, -s.truth, 5.0), 1.0);
  o.toward = Vec3::UnitZ();
  EXPECT_EQ(share_within(estimate_normals(s.points, o), s.truth, 5.0), 1.0);
}

TEST(EstimateNormals, CylinderRadialAndOutward) {
  const Shape s = cylinder(4000, 10.0, 40.0, 4);
  const Points n = estimate_normals(s.points);
  EXPECT_GT(share_within(n, s.truth, 5.0), 0.995);  // a few at the open rims tilt more
  EXPECT_EQ(share_within(n, s.truth, 90.0), 1.0);
}

TEST(EstimateNormals, RefusesBadInput) {
  EXPECT_THROW(estimate_normals(Points(2, 3)), std::invalid_argument);
  Points p = plane(50, 0.0, 5).points;
  p(7, 1) = std::nan("");
  EXPECT_THROW(estimate_normals(p), std::invalid_argument);
  NormalOptions o;
  o.neighbors = 2;
  EXPECT_THROW(estimate_normals(plane(50, 0.0, 5).points, o), std::invalid_argument);
  // Fewer points than neighbours: uses what there is.
  EXPECT_EQ(estimate_normals(plane(5, 0.0, 6).points).rows(), 5);
}

}  // namespace
}  // namespace vfreg::geometry
