#pragma once
// The scenario figures the report carries: the tracing error of section 5 (the slave's path
// against the true curve, ends truncated, both projected onto the plane that best fits the true
// curve) and the exploration's accuracy against the true tissue.

#include <vector>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot::app {

struct TraceMetrics {
  double rms_mm = 0.0;
  double completion_time_s = 0.0;  // operator start until the slave reached the curve's end
  bool completed = false;
  int samples = 0;
};

// rows: the recording from the operator's start; curve_task: the true curve (m, task frame,
// the probe centre's path over it). trim_m: arc length left out at each end.
TraceMetrics trace_metrics(const std::vector<RecordSample>& rows, double t_start,
                           const geometry::Points& curve_task, double trim_m);

struct MeanSd {
  double mean = 0.0, sd = 0.0;
};
MeanSd mean_sd(const std::vector<double>& v);

}  // namespace vfreg::robot::app
