#include "scan_noise.hpp"

#include <cmath>

#include "vfreg/geometry/transform.hpp"

namespace vfreg::phantom::detail {

Points gaussian_noise(Points p, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, sigma);
  if (sigma > 0.0) {
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      p.row(i) += Eigen::RowVector3d(g(rng), g(rng), g(rng));
  }
  return p;
}

Vec3 tilted(const Vec3& n, std::normal_distribution<double>& tilt, std::mt19937_64& rng) {
  const Vec3 axis = n.cross(Vec3(tilt(rng), tilt(rng), tilt(rng))).normalized();
  return geometry::rotation_about(axis, std::abs(tilt(rng))) * n;
}

PointSet with_noise_and_outliers(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 double noise_mm, double outlier_fraction, std::mt19937_64& rng) {
  const auto inliers = static_cast<Eigen::Index>(points.size());
  Points p(inliers, 3);
  for (Eigen::Index i = 0; i < inliers; ++i) p.row(i) = points[i].transpose();
  p = gaussian_noise(p, noise_mm, rng);
  const auto outliers =
      static_cast<Eigen::Index>(std::round(outlier_fraction * static_cast<double>(inliers)));
  PointSet s;
  s.points.resize(inliers + outliers, 3);
  s.normals.resize(inliers + outliers, 3);
  s.points.topRows(inliers) = p;
  for (Eigen::Index i = 0; i < inliers; ++i) s.normals.row(i) = normals[i].transpose();
  const Eigen::RowVector3d lo = p.colwise().minCoeff().array() - 5.0,
                           hi = p.colwise().maxCoeff().array() + 5.0;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (Eigen::Index i = inliers; i < s.points.rows(); ++i) {
    for (int d = 0; d < 3; ++d) s.points(i, d) = lo[d] + u(rng) * (hi[d] - lo[d]);
    s.normals.row(i) = Eigen::RowVector3d(g(rng), g(rng), g(rng)).normalized();
  }
  return s;
}

}  // namespace vfreg::phantom::detail
