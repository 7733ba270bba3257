#pragma once
// Rigid and similarity transforms of point sets, and the centroid/scale normalization of CPD.

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

// x ↦ s·R·x + t. Rigid when s = 1.
struct Similarity {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double s = 1.0;

  Vec3 apply(const Vec3& x) const { return s * (R * x) + t; }
  Points apply(const Points& x) const;
  // Normals rotate with R only (a similarity preserves angles).
  Points apply_to_normals(const Points& n) const { return n * R.transpose(); }
  PointSet apply(const PointSet& set) const {
    return {apply(set.points), apply_to_normals(set.normals)};
  }
  Similarity inverse() const;
  // (this ∘ other)(x) = this(other(x)).
  Similarity compose(const Similarity& other) const;
};

// Rotation of `angle_rad` about `axis` (need not be unit).
Mat3 rotation_about(const Vec3& axis, double angle_rad);

Vec3 centroid(const Points& points);

// Zero mean and unit RMS distance from the centroid (the normalization of Myronenko & Song).
struct Normalization {
  Vec3 center = Vec3::Zero();
  double scale = 1.0;  // RMS distance of the points from `center`, in the caller's units

  Points apply(const Points& x) const;  // (x − center) / scale
  Points undo(const Points& x) const;   // x·scale + center
  Vec3 apply(const Vec3& x) const { return (x - center) / scale; }
  Vec3 undo(const Vec3& x) const { return x * scale + center; }
};

// Throws std::invalid_argument for an empty set or one whose points all coincide.
Normalization normalization_of(const Points& points);

}  // namespace vfreg::geometry
