#include "vfreg/geometry/mesh_closest_point.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "support/allocation_counter.hpp"
#include "vfreg/geometry/primitives.hpp"

namespace vfreg::geometry {
namespace {

// Brute force over every triangle: the reference the indexed query must match.
MeshPoint brute_force(const TriangleMesh& m, const Vec3& q) {
  MeshPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < m.face_count(); ++f) {
    Vec3 w;
    const Vec3 c = closest_point_on_triangle(q, m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), w);
    if ((c - q).squaredNorm() < best_d2)
      best_d2 = (c - q).squaredNorm(), best.point = c, best.face = f, best.barycentric = w;
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

TEST(ClosestPointOnTriangle, RegionsAndBarycentrics) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  Vec3 w;
  EXPECT_TRUE(closest_point_on_triangle({0.2, 0.3, 5}, a, b, c, w).isApprox(Vec3(0.2, 0.3, 0)));
  EXPECT_TRUE(w.isApprox(Vec3(0.5, 0.2, 0.3)));
  EXPECT_TRUE(closest_point_on_triangle({-1, -1, 1}, a, b, c, w).isApprox(a));
  EXPECT_EQ(w, Vec3(1, 0, 0));
  EXPECT_TRUE(closest_point_on_triangle({0.5, -2, 0}, a, b, c, w).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_EQ(w[2], 0.0);
  EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c, w).isApprox(Vec3(0.5, 0.5, 0)));
  EXPECT_EQ(w[0], 0.0);
  // Degenerate (collinear) triangle: the closest point of its edges.
  const Vec3 p = closest_point_on_triangle({0.5, 1, 0}, a, b, Vec3(2, 0, 0), w);
  EXPECT_TRUE(p.isApprox(Vec3(0.5, 0, 0)));
}

TEST(MeshClosestPoint, PlaneMatchesTheAnalyticAnswer) {
  // z = 0.2x − 0.1y + 1 over 80 × 60 mm: the closest point is the orthogonal projection.
  const TriangleMesh plane =
      make_height_field([](double x, double y) { return 0.2 * x - 0.1 * y + 1; });
  const MeshClosestPoint index(plane);
  const Vec3 n = Vec3(-0.2, 0.1, 1).normalized();
  const double d0 = n.dot(Vec3(0, 0, 1));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-25, 25), h(-10, 10);
  for (int k = 0; k < 500; ++k) {
    const Vec3 q(u(rng), 0.8 * u(rng), h(rng));
    const double signed_d = n.dot(q) - d0;
    const Vec3 expected = q - signed_d * n;
    if (std::abs(expected.x()) > 39 || std::abs(expected.y()) > 29) continue;
    const MeshPoint mp = index.closest(q);
    EXPECT_LT((mp.point - expected).norm(), 1e-9);
    EXPECT_NEAR(mp.distance, signed_d, 1e-9);
    EXPECT_LT((mp.normal - n).norm(), 1e-9);
    EXPECT_NEAR(mp.barycentric.sum(), 1.0, 1e-12);
  }
}

TEST(MeshClosestPoint, SphereVertexDirectionsAreExact) {
  // For a convex mesh inscribed in a sphere, a query on the ray through a vertex, outside, is
  // closest to that vertex: distance (λ − 1)·r exactly.
  const double r = 10.0;
  const TriangleMesh sphere = make_icosphere(r, 4);
  const MeshClosestPoint index(sphere);
  for (Eigen::Index v = 0; v < sphere.vertex_count(); v += 37) {
    const Vec3 dir = sphere.vertices.row(v).transpose() / r;
    const MeshPoint mp = index.closest(1.3 * r * dir);
    EXPECT_LT((mp.point - r * dir).norm(), 1e-9) << "vertex " << v;
    EXPECT_NEAR(mp.distance, 0.3 * r, 1e-9);
    EXPECT_LT((mp.normal - dir).norm(), 5e-3);  // angle-weighted normal ≈ radial
  }
}

TEST(MeshClosestPoint, SphereAgreesWithAnalyticWithinFaceting) {
  const double r = 10.0;
  const TriangleMesh sphere = make_icosphere(r, 5);
  const MeshClosestPoint index(sphere);
  // Sagitta of the longest edge bounds how far the facets sit inside the true sphere.
  double longest = 0;
  for (Eigen::Index f = 0; f < sphere.face_count(); ++f)
    longest = std::max(longest, (sphere.corner(f, 0) - sphere.corner(f, 1)).norm());
  const double sagitta = longest * longest / (8 * r) * 2;
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> radius(0.2 * r, 2 * r);
  for (int k = 0; k < 300; ++k) {
    const Vec3 q = Vec3(g(rng), g(rng), g(rng)).normalized() * radius(rng);
    const MeshPoint mp = index.closest(q);
    EXPECT_NEAR(mp.distance, q.norm() - r, sagitta);
    EXPECT_EQ(mp.distance < 0, q.norm() < r - sagitta);
    EXPECT_NEAR(mp.point.norm(), r, sagitta);
  }
}

TEST(MeshClosestPoint, MatchesBruteForceWithSignsOnAClosedMesh) {
  TriangleMesh blob = make_icosphere(5.0, 3);
  for (Eigen::Index i = 0; i < blob.vertex_count(); ++i) {
    const Vec3 v = blob.vertices.row(i).transpose();
    blob.vertices.row(i) =
        (v * (1.0 + 0.3 * std::sin(3 * v.x()) * std::cos(2 * v.y()))).transpose();
  }
  compute_normals(blob);
  const MeshClosestPoint index(blob);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-9, 9);
  for (int k = 0; k < 400; ++k) {
    const Vec3 q(u(rng), u(rng), u(rng));
    const MeshPoint mp = index.closest(q);
    const MeshPoint ref = brute_force(blob, q);
    EXPECT_NEAR(std::abs(mp.distance), ref.distance, 1e-12);
    // Inside test by ray parity along +x as an independent sign check.
    int crossings = 0;
    for (Eigen::Index f = 0; f < blob.face_count(); ++f) {
      const Vec3 a = blob.corner(f, 0), b = blob.corner(f, 1), c = blob.corner(f, 2);
      const Vec3 e1 = b - a, e2 = c - a, d(1, 0.0001234, 0.0000567);
      const Vec3 pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-15) continue;
      const Vec3 tv = q - a;
      const double uu = tv.dot(pv) / det;
      const Vec3 qv = tv.cross(e1);
      const double vv = d.dot(qv) / det, t = e2.dot(qv) / det;
      if (uu >= 0 && vv >= 0 && uu + vv <= 1 && t > 0) ++crossings;
    }
    EXPECT_EQ(mp.distance < 0, crossings % 2 == 1) << "query " << q.transpose();
  }
}

TEST(MeshClosestPoint, QueryDoesNotAllocate) {
  const MeshClosestPoint index(make_icosphere(3.0, 4));
  double sum = 0;
  testing::AllocationScope scope;
  for (int k = 0; k < 200; ++k) sum += index.closest(Vec3(k * 0.05 - 5, 1, 2)).distance;
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_NE(sum, 0.0);
}

TEST(MeshClosestPoint, RejectsInvalidMeshes) {
  TriangleMesh bad = make_box({1, 1, 1});
  bad.faces(0, 0) = -1;
  EXPECT_THROW(MeshClosestPoint{bad}, std::invalid_argument);
  EXPECT_THROW(MeshClosestPoint{TriangleMesh{}}, std::invalid_argument);
  TriangleMesh nan = make_box({1, 1, 1});
  nan.vertices(3, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(MeshClosestPoint{nan}, std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
