#pragma once
// The next touch of an adaptive exploration (issue 29 item 2), chosen from the fixture's
// uncertainty instead of a raster over the whole region (Fig. 12a); in the spirit of guided
// probing (the paper's ref. [20]). Candidates are short straight scan segments at a few headings
// and single touches (zero-length segments), centred on a grid inside the region less its
// margin; each one's contacts are predicted from the current fixture's mesh below it
// (surface_below). Its score is the predicted reduction of the curve's squared error
// (touch_gain.hpp) per second of motion: travel from the probe, the scan, a per-touch overhead.
// Every predicted contact lies inside the region less its margin, and the tissue is there and
// followable (not too steep) at it and edge_margin_m around it: the probe keeps off the tissue's
// edges and walls. Task frame and SI, as the raster; planning allocates and runs off the
// real-time threads (between touches).

#include <optional>

#include "vfreg/robot/model/fixture_geometry.hpp"
#include "vfreg/robot/planning/explore_region.hpp"
#include "vfreg/robot/planning/surface_below.hpp"
#include "vfreg/robot/planning/touch_gain.hpp"

namespace vfreg::robot {

struct NextTouchOptions {
  double segment_length_m = 0.010;      // a scan segment's length
  int headings = 4;                     // segment directions over 180°; 0: single touches only
  double candidate_spacing_m = 0.0025;  // grid of candidate centres (the raster's line spacing)
  double contact_spacing_m = 0.001;     // predicted contacts along a segment; thin the recorded
                                        // contacts to about this (the pose term counts them)
  double scan_speed_m_s = 0.001;        // along the surface, in contact (RasterOptions)
  double travel_speed_m_s = 0.005;      // from the probe to a segment's start
  double overhead_s = 2.0;              // per touch: approach, settle onto the tissue, lift off
  SurfaceBelowOptions surface;          // its max_slope_deg: the edges the probe cannot follow
  double edge_margin_m = 0.002;         // followable tissue this far round every contact (±x, ±y)
  TouchGainOptions gain;

  static NextTouchOptions cartesian() { return {}; }
  static NextTouchOptions psm() {
    NextTouchOptions o;
    o.scan_speed_m_s = 0.004, o.travel_speed_m_s = 0.010;
    return o;
  }
};

// Where the exploration stands.
struct TouchState {
  geometry::PointSet contacts;                        // so far: points m, unit normals, task frame
  Eigen::Vector3d probe_m = Eigen::Vector3d::Zero();  // where the probe is now
};

struct TouchPlan {
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();  // equal for a single touch
  Eigen::Vector2d end_xy_m = Eigen::Vector2d::Zero();
  geometry::PointSet contacts;  // predicted, start to end: m, normals up
  double path_m = 0.0;          // along the predicted surface
  double travel_s = 0.0, scan_s = 0.0, overhead_s = 0.0;
  TouchGain gain;

  bool single_touch() const { return start_xy_m == end_xy_m; }
  double seconds() const { return travel_s + scan_s + overhead_s; }
  double score_m2_s() const { return gain.total_m2() / seconds(); }
};

struct NextTouch {
  std::optional<TouchPlan> best;  // the highest score; none when no candidate has contacts
  double max_gain_m2 = 0.0;       // the largest gain of any candidate (ExploreStop's input)
  int candidates = 0;             // scored: with contacts all along, inside the region
};

// Throws std::invalid_argument for a fixture without a curve or its confidence (or one of the
// wrong length, NaN/Inf), contacts without normals, a NaN/Inf probe, or bad options.
NextTouch plan_next_touch(const FixtureGeometry& fixture, const ExploreRegion& region,
                          const TouchState& state, const NextTouchOptions& options = {});

}  // namespace vfreg::robot
