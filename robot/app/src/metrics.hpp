#pragma once
// The scenario figures the report carries: the tracing error of section 5 (the slave's path
// against the true curve, ends truncated, both projected onto the plane that best fits the true
// curve) and the exploration's accuracy against the true tissue.

#include <algorithm>
#include <vector>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot::app {

struct TraceMetrics {
  double rms_mm = 0.0;
  double completion_time_s = 0.0;  // operator start until the slave reached the curve's end
  bool completed = false;
  int samples = 0;
};

// The true curve projected onto the plane that best fits it (section 5), and where along it a
// point of the slave's path falls.
class CurveProjection {
 public:
  explicit CurveProjection(const geometry::Points& curve);  // ≥ 2 points (m)
  geometry::PolylinePoint closest(const Vec3& p) const;     // on the projected curve
  double length() const { return length_; }
  // Where the end zone starts: the last trim_m of the curve, where a trial is complete and the
  // error is no longer counted.
  double end_zone(double trim_m) const { return length_ - std::max(trim_m, 1e-4); }

 private:
  Vec3 c_, n_;
  geometry::Points flat_;
  double length_ = 0.0;
};

// rows: the recording from the operator's start; curve: the true curve (task frame, the probe
// centre's path over it) projected. trim_m: arc length left out at each end; the trial is
// complete when the slave enters the end zone (the paper's users were told not to stop exactly
// at the ends, and that stretch is left out of the error too).
TraceMetrics trace_metrics(const std::vector<RecordSample>& rows, double t_start,
                           const CurveProjection& curve, double trim_m);

struct MeanSd {
  double mean = 0.0, sd = 0.0;
};
MeanSd mean_sd(const std::vector<double>& v);

}  // namespace vfreg::robot::app
