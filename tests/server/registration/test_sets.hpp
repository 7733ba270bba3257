#pragma once
// Point sets with known answers for the registration tests.

#include <random>

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/geometry/transform.hpp"

namespace vfreg::testsets {

using geometry::Points;

inline Points random_cloud(Eigen::Index n, unsigned seed, double spread = 10.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, spread);
  Points p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) << g(rng), 0.7 * g(rng), 0.4 * g(rng);
  return p;
}

inline Points with_noise(Points p, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    p.row(i) += Eigen::RowVector3d(g(rng), g(rng), g(rng));
  return p;
}

// Appends `count` uniform outliers in the bounding box of p, grown by 20 %.
inline Points with_outliers(const Points& p, Eigen::Index count, unsigned seed) {
  const Eigen::RowVector3d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff(),
                           pad = 0.2 * (hi - lo);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points out(p.rows() + count, 3);
  out.topRows(p.rows()) = p;
  for (Eigen::Index i = 0; i < count; ++i) {
    for (int d = 0; d < 3; ++d)
      out(p.rows() + i, d) = lo[d] - pad[d] + u(rng) * (hi[d] - lo[d] + 2 * pad[d]);
  }
  return out;
}

// An organ-like closed surface: an ellipsoidal blob, sampled evenly (mm).
inline Points blob(Eigen::Index n, unsigned seed) {
  geometry::TriangleMesh m = geometry::make_icosphere(1.0, 4);
  for (Eigen::Index i = 0; i < m.vertex_count(); ++i) {
    const geometry::Vec3 v = m.vertices.row(i).transpose();
    m.vertices.row(i) << 40.0 * v.x(), 28.0 * v.y() * (1.0 + 0.2 * v.x()),
        15.0 * v.z() + 4.0 * v.x() * v.x();
  }
  geometry::compute_normals(m);
  return geometry::sample_surface(m, {.count = n, .seed = seed}).points;
}

// A smooth known deformation (mm): bending and a bump, a few millimetres.
inline Points deform(const Points& p) {
  Points out = p;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double x = p(i, 0), y = p(i, 1);
    out(i, 2) += 3.0 * std::sin(x / 25.0) + 2.0 * std::exp(-(x * x + y * y) / 400.0);
    out(i, 0) += 1.5 * std::cos(y / 20.0);
  }
  return out;
}

inline double rms(const Points& a, const Points& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

inline double extent(const Points& p) {
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
}

}  // namespace vfreg::testsets
