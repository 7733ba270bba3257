#pragma once
// Internal to vfreg_phantom: the measurement errors the phantom and the family give a simulated
// robot exploration (the same draws from the same stream, so a seed gives the same data).

#include <random>
#include <vector>

#include "vfreg/geometry/types.hpp"

namespace vfreg::phantom::detail {

using geometry::Points;
using geometry::PointSet;
using geometry::Vec3;

// Isotropic Gaussian noise of `sigma` on every point (none drawn when sigma is 0).
Points gaussian_noise(Points p, double sigma, std::mt19937_64& rng);

// A contact normal as the force-based estimate gives it: turned by |tilt| about an axis
// perpendicular to it.
Vec3 tilted(const Vec3& n, std::normal_distribution<double>& tilt, std::mt19937_64& rng);

// The exploration set: `points` (noise `noise_mm` added) with `normals`, then
// round(outlier_fraction × inliers) outliers uniform in their bounding box grown by 5 mm, with
// random unit normals.
PointSet with_noise_and_outliers(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 double noise_mm, double outlier_fraction, std::mt19937_64& rng);

}  // namespace vfreg::phantom::detail
