#pragma once
// The tissue's surface below a point of the task frame's XY plane, seen from above as the raster
// sees it (section 3.3: XY planned, Z from the robot): where a probe lowered there would touch,
// and the normal it would estimate (section 3.1). The tissue is taken as height-field-like; the
// vertical line is intersected by Newton steps on the closest face's plane, so it needs only
// geometry's closest point. Off the real-time threads.

#include <optional>

#include "vfreg/geometry/mesh_closest_point.hpp"

namespace vfreg::robot {

struct SurfaceBelowOptions {
  double max_slope_deg = 60.0;  // steeper is an edge the probe cannot follow: no contact there
  double tolerance_m = 1e-6;    // how close in XY the surface point must come to the query
  int iterations = 8;
};

// The surface point (normal oriented up, +z) under xy_m, or none where the mesh has no point
// there (off its footprint) or its slope is too steep. z_top_m: a height above the whole mesh.
std::optional<geometry::MeshPoint> surface_below(const geometry::MeshClosestPoint& surface,
                                                 const Eigen::Vector2d& xy_m, double z_top_m,
                                                 const SurfaceBelowOptions& options = {});

}  // namespace vfreg::robot
