#pragma once
// The raster scan of section 3.3 (Fig. 12a): from a start point and via points the user picks,
// projected to the base XY plane, boustrophedon lines at a given spacing cover their enclosing
// (convex) polygon; P_XY are the turn points in order, and the path runs them at constant speed.
// Z comes from the robot in real time. Planning allocates (configuration time); sampling the
// plan at a time is real-time safe.

#include <Eigen/Core>

#include "vfreg/geometry/types.hpp"

namespace vfreg::robot {

struct RasterOptions {
  double line_spacing_m = 0.0025;
  double speed_m_s = 0.001;  // 1 mm/s for the Cartesian robot; 4 mm/s for the PSM

  static RasterOptions cartesian() { return {}; }
  static RasterOptions psm() { return {0.0025, 0.004}; }
};

using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct RasterPlan {
  Points2 P_xy;           // N_p × 2: the start, then each line's ends in driving order
  Eigen::VectorXd times;  // s at each row of P_xy
  Points2 polygon;        // the enclosing polygon (counter-clockwise)
  double speed_m_s = 0.0;

  double duration() const { return times.size() ? times[times.size() - 1] : 0.0; }
  Eigen::Vector2d at(double t) const;        // RT-safe
  Eigen::Vector2d velocity(double t) const;  // RT-safe
};

// Throws std::invalid_argument for fewer than 3 non-collinear points, a spacing or speed ≤ 0.
RasterPlan plan_raster(const geometry::Points& reference_points, const RasterOptions& options = {});

// One straight scan segment from a to b (an adaptive exploration's touch, next_touch.hpp; a == b:
// a single touch) as a plan the scan runs like a raster's. polygon: the region it lies in.
// Throws std::invalid_argument for NaN/Inf ends or a speed ≤ 0.
RasterPlan plan_segment(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double speed_m_s,
                        Points2 polygon = {});

// The convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
Points2 convex_hull(const Points2& points);

}  // namespace vfreg::robot
