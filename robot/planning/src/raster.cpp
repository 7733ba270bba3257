#include "vfreg/robot/planning/raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace vfreg::robot {
namespace {

using V2 = Eigen::Vector2d;

double cross(const V2& o, const V2& a, const V2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Where the line y = c (in the sweep frame) crosses the convex polygon: [lo, hi] in x.
bool chord(const std::vector<V2>& poly, double c, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const V2& a = poly[i];
    const V2& b = poly[(i + 1) % poly.size()];
    if ((a.y() - c) * (b.y() - c) > 0.0 || a.y() == b.y()) {
      if (a.y() == c) lo = std::min(lo, a.x()), hi = std::max(hi, a.x());
      continue;
    }
    const double x = a.x() + (c - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return lo <= hi;
}

}  // namespace

Points2 convex_hull(const Points2& in) {
  std::vector<V2> p(in.rows());
  for (Eigen::Index i = 0; i < in.rows(); ++i) p[i] = in.row(i).transpose();
  std::sort(p.begin(), p.end(), [](const V2& a, const V2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<V2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  Points2 out(k > 1 ? k - 1 : k, 2);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = h[i].transpose();
  return out;
}

RasterPlan plan_raster(const geometry::Points& refs, const RasterOptions& o) {
  if (!(o.line_spacing_m > 0.0) || !(o.speed_m_s > 0.0))
    throw std::invalid_argument("plan_raster: line spacing and speed must be > 0");
  if (refs.rows() < 3 || !refs.allFinite())
    throw std::invalid_argument("plan_raster: needs a start and at least 2 via points, finite");
  Points2 xy = refs.leftCols<2>();  // the projection onto the base XY plane
  RasterPlan plan;
  plan.speed_m_s = o.speed_m_s;
  plan.polygon = convex_hull(xy);
  if (plan.polygon.rows() < 3)
    throw std::invalid_argument("plan_raster: the reference points are collinear");
  // Lines along the polygon's longer side of its bounding box: fewer turns.
  const V2 lo = plan.polygon.colwise().minCoeff(), hi = plan.polygon.colwise().maxCoeff();
  const bool along_x = (hi - lo).x() >= (hi - lo).y();
  auto to_sweep = [&](const V2& p) { return along_x ? p : V2(p.y(), p.x()); };
  auto from_sweep = [&](const V2& p) { return along_x ? p : V2(p.y(), p.x()); };
  std::vector<V2> poly;
  for (Eigen::Index i = 0; i < plan.polygon.rows(); ++i)
    poly.push_back(to_sweep(plan.polygon.row(i).transpose()));
  const V2 start = to_sweep(xy.row(0).transpose());
  const V2 slo = to_sweep(lo), shi = to_sweep(hi);
  // Lines at most `spacing` apart, the first and last spacing/2 inside the edges, so that every
  // point of the polygon is within spacing/2 of a line (in the sweep direction).
  const double height = shi.y() - slo.y();
  const int lines = std::max(1, static_cast<int>(std::ceil(height / o.line_spacing_m)));
  const double step = height / lines;
  std::vector<double> ys;
  for (int k = 0; k < lines; ++k) ys.push_back(slo.y() + (k + 0.5) * step);
  if (std::abs(start.y() - shi.y()) < std::abs(start.y() - slo.y()))
    std::reverse(ys.begin(), ys.end());
  std::vector<V2> path = {start};
  bool forward = std::abs(start.x() - slo.x()) <= std::abs(start.x() - shi.x());
  for (double y : ys) {
    double a, b;
    if (!chord(poly, y, a, b)) continue;
    path.emplace_back(forward ? a : b, y);
    path.emplace_back(forward ? b : a, y);
    forward = !forward;
  }
  plan.P_xy.resize(static_cast<Eigen::Index>(path.size()), 2);
  plan.times.resize(static_cast<Eigen::Index>(path.size()));
  double t = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const V2 p = from_sweep(path[i]);
    if (i > 0) t += (p - plan.P_xy.row(i - 1).transpose()).norm() / o.speed_m_s;
    plan.P_xy.row(i) = p.transpose();
    plan.times[i] = t;
  }
  return plan;
}

RasterPlan plan_segment(const V2& a, const V2& b, double speed_m_s, Points2 polygon) {
  if (!a.allFinite() || !b.allFinite())
    throw std::invalid_argument("plan_segment: an end is NaN or Inf");
  if (!(speed_m_s > 0.0)) throw std::invalid_argument("plan_segment: speed must be > 0");
  RasterPlan plan;
  plan.P_xy.resize(2, 2);
  plan.P_xy.row(0) = a.transpose();
  plan.P_xy.row(1) = b.transpose();
  plan.times.resize(2);
  plan.times << 0.0, (b - a).norm() / speed_m_s;
  plan.polygon = std::move(polygon);
  plan.speed_m_s = speed_m_s;
  return plan;
}

Eigen::Vector2d RasterPlan::at(double t) const {
  if (P_xy.rows() == 0) return V2::Zero();
  if (t <= 0.0) return P_xy.row(0).transpose();
  if (t >= duration()) return P_xy.row(P_xy.rows() - 1).transpose();
  const auto it = std::upper_bound(times.data(), times.data() + times.size(), t);
  const Eigen::Index i = it - times.data();  // times[i-1] <= t < times[i]
  const double span = times[i] - times[i - 1];
  const double u = span > 0.0 ? (t - times[i - 1]) / span : 0.0;
  return (P_xy.row(i - 1) + u * (P_xy.row(i) - P_xy.row(i - 1))).transpose();
}

Eigen::Vector2d RasterPlan::velocity(double t) const {
  if (P_xy.rows() < 2 || t < 0.0 || t >= duration()) return V2::Zero();
  const auto it = std::upper_bound(times.data(), times.data() + times.size(), t);
  const Eigen::Index i = it - times.data();
  const V2 d = (P_xy.row(i) - P_xy.row(i - 1)).transpose();
  const double n = d.norm();
  return n > 0.0 ? V2(d / n * speed_m_s) : V2::Zero();
}

}  // namespace vfreg::robot
