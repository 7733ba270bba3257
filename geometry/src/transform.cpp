#include "vfreg/geometry/transform.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace vfreg::geometry {

Points Similarity::apply(const Points& x) const {
  Points y = s * (x * R.transpose());
  y.rowwise() += t.transpose();
  return y;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.R = R.transpose();
  inv.s = 1.0 / s;
  inv.t = -inv.s * (inv.R * t);
  return inv;
}

Similarity Similarity::compose(const Similarity& other) const {
  Similarity c;
  c.R = R * other.R;
  c.s = s * other.s;
  c.t = s * (R * other.t) + t;
  return c;
}

Mat3 rotation_about(const Vec3& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

Vec3 centroid(const Points& points) {
  if (points.rows() == 0) throw std::invalid_argument("centroid: empty point set");
  return points.colwise().mean().transpose();
}

Points Normalization::apply(const Points& x) const {
  Points y = x;
  y.rowwise() -= center.transpose();
  return y / scale;
}

Points Normalization::undo(const Points& x) const {
  Points y = x * scale;
  y.rowwise() += center.transpose();
  return y;
}

Normalization normalization_of(const Points& points) {
  Normalization n;
  n.center = centroid(points);
  const double ms = (points.rowwise() - n.center.transpose()).rowwise().squaredNorm().mean();
  n.scale = std::sqrt(ms);
  if (!(n.scale > 0.0) || !std::isfinite(n.scale)) {
    throw std::invalid_argument("normalization_of: the points all coincide or are not finite");
  }
  return n;
}

}  // namespace vfreg::geometry
