#include "vfreg/robot/planning/next_touch.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace vfreg::robot {
namespace {

using V2 = Eigen::Vector2d;

void require_options(const NextTouchOptions& o) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!(o.segment_length_m >= 0.0) || !std::isfinite(o.segment_length_m) || o.headings < 0)
    throw std::invalid_argument("NextTouchOptions: segment_length_m and headings must be >= 0");
  if (!positive(o.candidate_spacing_m) || !positive(o.contact_spacing_m))
    throw std::invalid_argument("NextTouchOptions: candidate and contact spacings must be > 0");
  if (!positive(o.scan_speed_m_s) || !positive(o.travel_speed_m_s))
    throw std::invalid_argument("NextTouchOptions: scan and travel speeds must be > 0");
  if (!positive(o.overhead_s))  // a touch takes time: no candidate scores for free
    throw std::invalid_argument("NextTouchOptions: overhead_s must be finite and > 0");
  if (!(o.edge_margin_m >= 0.0) || !std::isfinite(o.edge_margin_m))
    throw std::invalid_argument("NextTouchOptions: edge_margin_m must be finite and >= 0");
  if (!(o.surface.max_slope_deg > 0.0 && o.surface.max_slope_deg <= 90.0))
    throw std::invalid_argument("NextTouchOptions: surface.max_slope_deg must be in (0, 90]");
}

// The contacts a probe would make from a to b (one for a touch), or none if any of them falls
// outside the region, or off the mesh or on too steep a slope at or round it.
std::optional<geometry::PointSet> predict_contacts(const FixtureGeometry& f,
                                                   const ExploreRegion& region, const V2& a,
                                                   const V2& b, double z_top,
                                                   const NextTouchOptions& o) {
  const double length = (b - a).norm();
  const Eigen::Index n =
      length > 0.0 ? static_cast<Eigen::Index>(std::ceil(length / o.contact_spacing_m)) + 1 : 1;
  geometry::PointSet c;
  c.points.resize(n, 3), c.normals.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const V2 xy = n > 1 ? V2(a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1)) : a;
    if (!region.contains(xy)) return std::nullopt;
    const auto m = surface_below(f.surface, xy, z_top, o.surface);
    if (!m) return std::nullopt;
    if (o.edge_margin_m > 0.0)
      for (const V2& d : {V2(1, 0), V2(-1, 0), V2(0, 1), V2(0, -1)})
        if (!surface_below(f.surface, xy + o.edge_margin_m * d, z_top, o.surface))
          return std::nullopt;
    c.points.row(k) = m->point.transpose(), c.normals.row(k) = m->normal.transpose();
  }
  return c;
}

// Candidate centres: a grid at the spacing, centred on the region's bounding box less the margin.
std::vector<V2> grid(const ExploreRegion& region, double spacing) {
  const V2 lo = region.lo().array() + region.margin(), hi = region.hi().array() - region.margin();
  std::vector<V2> out;
  if ((hi.array() < lo.array()).any()) return out;
  const V2 extent = hi - lo;
  const int nx = static_cast<int>(std::floor(extent.x() / spacing)) + 1;
  const int ny = static_cast<int>(std::floor(extent.y() / spacing)) + 1;
  const V2 first = lo + 0.5 * (extent - spacing * V2(nx - 1, ny - 1));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const V2 p = first + spacing * V2(i, j);
      if (region.contains(p)) out.push_back(p);
    }
  return out;
}

}  // namespace

NextTouch plan_next_touch(const FixtureGeometry& fixture, const ExploreRegion& region,
                          const TouchState& state, const NextTouchOptions& o) {
  require_options(o);
  if (!state.probe_m.allFinite())
    throw std::invalid_argument("next touch: a NaN/Inf probe position");
  const TouchGainModel model(fixture.curve, fixture.curve_error_m, state.contacts, o.gain);
  const double z_top = fixture.surface.mesh().vertices.col(2).maxCoeff() + 0.01;
  std::vector<V2> directions;  // a touch, then each heading over 180° (both ways are driven)
  directions.push_back(V2::Zero());
  if (o.segment_length_m > 0.0)
    for (int h = 0; h < o.headings; ++h) {
      const double a = std::numbers::pi * h / o.headings;
      directions.emplace_back(std::cos(a), std::sin(a));
    }
  NextTouch out;
  for (const V2& centre : grid(region, o.candidate_spacing_m)) {
    for (const V2& d : directions) {
      const V2 half = 0.5 * o.segment_length_m * d;
      auto contacts = predict_contacts(fixture, region, centre - half, centre + half, z_top, o);
      if (!contacts) continue;
      TouchPlan p;
      p.start_xy_m = centre - half, p.end_xy_m = centre + half;
      const Eigen::Index last = contacts->size() - 1;
      const double to_start = (contacts->points.row(0).transpose() - state.probe_m).norm();
      const double to_end = (contacts->points.row(last).transpose() - state.probe_m).norm();
      if (to_end < to_start) {  // drive it from its nearer end
        std::swap(p.start_xy_m, p.end_xy_m);
        contacts->points = contacts->points.colwise().reverse().eval();
        contacts->normals = contacts->normals.colwise().reverse().eval();
      }
      p.travel_s = std::min(to_start, to_end) / o.travel_speed_m_s;
      for (Eigen::Index k = 0; k < last; ++k)
        p.path_m += (contacts->points.row(k + 1) - contacts->points.row(k)).norm();
      p.scan_s = p.path_m / o.scan_speed_m_s;
      p.overhead_s = o.overhead_s;
      p.gain = model.predict(*contacts);
      p.contacts = std::move(*contacts);
      ++out.candidates;
      out.max_gain_m2 = std::max(out.max_gain_m2, p.gain.total_m2());
      if (!out.best || p.score_m2_s() > out.best->score_m2_s()) out.best = std::move(p);
    }
  }
  return out;
}

}  // namespace vfreg::robot
