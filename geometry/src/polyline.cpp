#include "vfreg/geometry/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vfreg::geometry {

Eigen::VectorXd cumulative_arc_length(const Points& polyline) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(polyline.rows());
  for (Eigen::Index i = 1; i < polyline.rows(); ++i) {
    s[i] = s[i - 1] + (polyline.row(i) - polyline.row(i - 1)).norm();
  }
  return s;
}

double arc_length(const Points& polyline) {
  return polyline.rows() < 2 ? 0.0 : cumulative_arc_length(polyline)(polyline.rows() - 1);
}

Vec3 point_at_arc_length(const Points& polyline, const Eigen::VectorXd& s, double at) {
  const Eigen::Index n = polyline.rows();
  at = std::clamp(at, 0.0, s[n - 1]);
  const auto hi = std::upper_bound(s.data(), s.data() + n, at) - s.data();
  const Eigen::Index i = std::clamp<Eigen::Index>(hi - 1, 0, n - 2);
  const double len = s[i + 1] - s[i];
  const double t = len > 0.0 ? (at - s[i]) / len : 0.0;
  return ((1.0 - t) * polyline.row(i) + t * polyline.row(i + 1)).transpose();
}

Points resample_polyline(const Points& polyline, double spacing) {
  if (polyline.rows() < 2) {
    throw std::invalid_argument("resample_polyline: need at least 2 points, got " +
                                std::to_string(polyline.rows()));
  }
  require_finite(polyline, "resample_polyline input");
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw std::invalid_argument("resample_polyline: spacing must be > 0");
  }
  const Eigen::VectorXd s = cumulative_arc_length(polyline);
  const double total = s[s.size() - 1];
  if (!(total > 0.0))
    throw std::invalid_argument("resample_polyline: the polyline has zero length");
  const double segments = std::max(1.0, std::round(total / spacing));
  if (segments > 1e8) throw std::invalid_argument("resample_polyline: spacing too small");
  const auto n = static_cast<Eigen::Index>(segments);
  Points out(n + 1, 3);
  for (Eigen::Index k = 0; k <= n; ++k) {
    out.row(k) = point_at_arc_length(polyline, s, total * static_cast<double>(k) / segments);
  }
  return out;
}

PolylinePoint closest_point_on_polyline(const Points& polyline, const Vec3& q) {
  PolylinePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  double best_d2 = best.distance, s = 0.0;
  Vec3 last_dir = Vec3::Zero();
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i) {
    const Vec3 a = polyline.row(i).transpose(), b = polyline.row(i + 1).transpose();
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm(), len = std::sqrt(len2);
    const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3 c = a + t * ab;
    const double d2 = (q - c).squaredNorm();
    if (len > 0.0) last_dir = ab / len;
    if (d2 < best_d2) {
      best_d2 = d2;
      best.point = c, best.segment = i, best.t = t, best.arc_length = s + t * len;
      best.tangent = last_dir;
    }
    s += len;
  }
  if (best.segment >= 0) best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace vfreg::geometry
