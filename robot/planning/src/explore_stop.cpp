#include "vfreg/robot/planning/explore_stop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vfreg/geometry/types.hpp"

namespace vfreg::robot {

std::string_view to_string(ExploreStopReason r) {
  switch (r) {
    case ExploreStopReason::none:
      return "continue";
    case ExploreStopReason::target:
      return "target";
    case ExploreStopReason::budget:
      return "budget";
    case ExploreStopReason::region_exhausted:
      return "region_exhausted";
  }
  return "continue";
}

double predicted_error_mm(const Eigen::VectorXd& e) {
  if (e.size() == 0) throw std::invalid_argument("explore stop: the curve carries no confidence");
  geometry::require_errors(e, e.size(), "explore stop: curve confidence");
  std::vector<double> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end());
  const double at = 0.95 * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(at);
  const double hi = i + 1 < v.size() ? v[i + 1] : v[i];
  return (v[i] + (at - static_cast<double>(i)) * (hi - v[i])) * 1e3;
}

ExploreStop::ExploreStop(const ExploreStopOptions& o) : o_(o) {
  if (!(o.target_error_mm > 0.0) || !std::isfinite(o.target_error_mm))
    throw std::invalid_argument("ExploreStop: target_error_mm must be finite and > 0");
  if (!(o.budget_s > 0.0))
    throw std::invalid_argument("ExploreStop: budget_s must be > 0 (inf: none)");
  if (!(o.min_gain_mm2 >= 0.0) || !std::isfinite(o.min_gain_mm2))
    throw std::invalid_argument("ExploreStop: min_gain_mm2 must be finite and >= 0");
}

StopDecision ExploreStop::decide(double elapsed_s, const Eigen::VectorXd& curve_error_m,
                                 double max_gain_m2) const {
  if (std::isnan(elapsed_s) || std::isnan(max_gain_m2))
    throw std::invalid_argument("ExploreStop: a NaN elapsed time or gain");
  StopDecision d;
  d.predicted_error_mm = predicted_error_mm(curve_error_m);
  if (d.predicted_error_mm <= o_.target_error_mm) {
    d.reason = ExploreStopReason::target;
  } else if (elapsed_s >= o_.budget_s) {
    d.reason = ExploreStopReason::budget;
  } else if (!(max_gain_m2 * 1e6 > o_.min_gain_mm2)) {
    d.reason = ExploreStopReason::region_exhausted;
  }
  return d;
}

}  // namespace vfreg::robot
