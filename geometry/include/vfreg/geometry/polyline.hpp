#pragma once
// Ordered 3-D polylines (VF curves as point sequences): arc length, resampling, closest point.

#include <Eigen/Core>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

// Cumulative arc length at each vertex: s(0) = 0, s(n-1) = total length.
Eigen::VectorXd cumulative_arc_length(const Points& polyline);
double arc_length(const Points& polyline);

// Points at constant arc-length spacing along the polyline, both ends kept. The spacing used is
// total/round(total/spacing), the nearest that divides the length evenly.
// Throws std::invalid_argument for fewer than 2 points, zero length, NaN, or spacing <= 0.
Points resample_polyline(const Points& polyline, double spacing);

// Point at arc length s (clamped to [0, total]).
Vec3 point_at_arc_length(const Points& polyline, const Eigen::VectorXd& cumulative, double s);

struct PolylinePoint {
  Vec3 point = Vec3::Zero();    // closest point on the polyline
  Eigen::Index segment = -1;    // segment index (from vertex `segment` to `segment + 1`); -1: none
  double t = 0.0;               // position within the segment, 0..1
  double arc_length = 0.0;      // from the start of the polyline to `point`
  Vec3 tangent = Vec3::Zero();  // unit direction of travel at `point`
  double distance = 0.0;        // |query − point|
};

// Exact closest point over all segments: O(n), no allocation (real-time safe). For fewer than two
// points the result has segment = -1 and infinite distance.
PolylinePoint closest_point_on_polyline(const Points& polyline, const Vec3& query);

}  // namespace vfreg::geometry
