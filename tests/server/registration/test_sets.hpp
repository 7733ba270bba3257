#pragma once
// Point sets with known answers for the registration tests.

#include <random>

#include "vfreg/geometry/sampling.hpp"
#include "vfreg/geometry/transform.hpp"
#include "vfreg/phantom/blob.hpp"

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

// The organ-like blob of vfreg::phantom, sampled evenly (mm).
inline Points blob(Eigen::Index n, unsigned seed) {
  return geometry::sample_surface(phantom::blob_mesh(4), {.count = n, .seed = seed}).points;
}

// Its smooth known deformation: bending and a bump, a few millimetres.
inline Points deform(const Points& p) {
  return phantom::bend_blob(p);
}

inline double rms(const Points& a, const Points& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

inline double extent(const Points& p) {
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
}

}  // namespace vfreg::testsets
