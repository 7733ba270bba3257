#pragma once
// Basic geometric types shared by every vfreg library: N×3 point matrices, one point per row.

#include <Eigen/Dense>
#include <cstdint>
#include <string_view>

namespace vfreg::geometry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
// N×3 doubles, row-major so that each point is contiguous (kd-trees, E-step tiles).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// F×3 vertex indices, counter-clockwise seen from outside.
using Faces = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A point set with optional unit normals (empty, or one row per point).
struct PointSet {
  Points points;
  Points normals;

  Eigen::Index size() const { return points.rows(); }
  bool has_normals() const { return normals.rows() > 0; }
};

// Throws std::invalid_argument naming `what` and the first bad row if any coordinate is NaN/Inf.
void require_finite(const Points& points, std::string_view what);

// Per-element estimated errors (mm, as fixture versions carry them): empty, or `count` finite
// values >= 0. Throws std::invalid_argument "WHAT: N values for COUNT elements" or
// "WHAT: value I is not a finite error >= 0".
void require_errors(const Eigen::Ref<const Eigen::VectorXd>& errors, Eigen::Index count,
                    std::string_view what);
// Throws std::invalid_argument unless normals are empty or match points row for row, finite.
void require_valid(const PointSet& set, std::string_view what);

}  // namespace vfreg::geometry
