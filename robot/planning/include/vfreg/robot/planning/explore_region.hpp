#pragma once
// Where an adaptive exploration may touch (issue 29 item 2): the region the user gives (or the
// tissue's footprint), in the task frame's XY plane as the raster's (Fig. 12a) polygon, less a
// margin from its edges. A bound, not a raster to fill. Any simple polygon, either orientation.
// Built and queried off the real-time threads.

#include "vfreg/robot/planning/raster.hpp"

namespace vfreg::robot {

class ExploreRegion {
 public:
  // Throws std::invalid_argument for fewer than 3 vertices, NaN/Inf, a zero area, a margin < 0,
  // or a margin that leaves nothing of the polygon.
  ExploreRegion(Points2 polygon_m, double margin_m);

  // Inside the polygon and at least the margin from each of its edges.
  bool contains(const Eigen::Vector2d& p_m) const;
  // The distance from p to the polygon's boundary, positive inside, negative outside.
  double depth(const Eigen::Vector2d& p_m) const;

  const Points2& polygon() const { return polygon_; }
  double margin() const { return margin_m_; }
  Eigen::Vector2d lo() const { return polygon_.colwise().minCoeff().transpose(); }
  Eigen::Vector2d hi() const { return polygon_.colwise().maxCoeff().transpose(); }

 private:
  Points2 polygon_;
  double margin_m_ = 0.0;
};

}  // namespace vfreg::robot
