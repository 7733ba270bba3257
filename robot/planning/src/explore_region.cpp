#include "vfreg/robot/planning/explore_region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vfreg::robot {
namespace {

using V2 = Eigen::Vector2d;

double segment_distance(const V2& p, const V2& a, const V2& b) {
  const V2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace

ExploreRegion::ExploreRegion(Points2 polygon_m, double margin_m)
    : polygon_(std::move(polygon_m)), margin_m_(margin_m) {
  if (polygon_.rows() < 3)
    throw std::invalid_argument("ExploreRegion: a polygon of " + std::to_string(polygon_.rows()) +
                                " points (at least 3)");
  if (!polygon_.allFinite()) throw std::invalid_argument("ExploreRegion: a NaN/Inf vertex");
  if (!(margin_m_ >= 0.0) || !std::isfinite(margin_m_))
    throw std::invalid_argument("ExploreRegion: the margin must be finite and >= 0");
  double area2 = 0.0;  // shoelace
  for (Eigen::Index i = 0, n = polygon_.rows(); i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    area2 += polygon_(i, 0) * polygon_(j, 1) - polygon_(j, 0) * polygon_(i, 1);
  }
  const V2 extent = hi() - lo();
  if (!(std::abs(area2) > 1e-12 * extent.squaredNorm()))
    throw std::invalid_argument("ExploreRegion: the polygon has no area");
  // The deepest point on a fine grid: the margin must leave some of the polygon.
  constexpr int kGrid = 64;
  double deepest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j)
      deepest = std::max(deepest, depth(lo() + V2(extent.x() * i / kGrid, extent.y() * j / kGrid)));
  if (!(deepest > margin_m_))
    throw std::invalid_argument("ExploreRegion: a margin of " + std::to_string(margin_m_ * 1e3) +
                                " mm swallows the region (its deepest point is " +
                                std::to_string(deepest * 1e3) + " mm inside)");
}

double ExploreRegion::depth(const V2& p) const {
  bool inside = false;  // even-odd crossings of a ray along +x
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0, n = polygon_.rows(); i < n; ++i) {
    const V2 a = polygon_.row(i).transpose(), b = polygon_.row((i + 1) % n).transpose();
    d = std::min(d, segment_distance(p, a, b));
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))
      inside = !inside;
  }
  return inside ? d : -d;
}

bool ExploreRegion::contains(const V2& p) const {
  return depth(p) >= margin_m_;
}

}  // namespace vfreg::robot
