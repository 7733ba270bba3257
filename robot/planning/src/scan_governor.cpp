#include "vfreg/robot/planning/scan_governor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vfreg::robot {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ScanGovernorOptions::") + field + ": " + what);
}

}  // namespace

void validate(const ScanGovernorOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(o.force_tolerance_N), "force_tolerance_N", "must be finite and > 0");
  require(positive(o.tracking_tolerance_m), "tracking_tolerance_m", "must be finite and > 0");
  require(std::isfinite(o.min_fraction) && o.min_fraction > 0.0 && o.min_fraction <= 1.0,
          "min_fraction", "must be in (0, 1]");
  require(std::isfinite(o.dead_band) && o.dead_band >= 0.0 && o.dead_band < 1.0, "dead_band",
          "must be in [0, 1)");
  require(positive(o.slow_down_rate_1_s), "slow_down_rate_1_s", "must be finite and > 0");
  require(positive(o.speed_up_rate_1_s), "speed_up_rate_1_s", "must be finite and > 0");
}

double governor_target(double force_error_N, double tracking_error_m,
                       const ScanGovernorOptions& o) {
  const double e =
      std::hypot(force_error_N / o.force_tolerance_N, tracking_error_m / o.tracking_tolerance_m);
  if (!(e < 1.0)) return o.min_fraction;  // NaN included
  const double u = std::max(0.0, (e - o.dead_band) / (1.0 - o.dead_band));
  const double s = u * u * (3.0 - 2.0 * u);
  return 1.0 - (1.0 - o.min_fraction) * s;
}

double ScanGovernor::update(double force_error_N, double tracking_error_m, double dt) {
  if (!o_.enabled) return g_ = 1.0;
  if (!(dt > 0.0)) return g_;
  const double target = governor_target(force_error_N, tracking_error_m, o_);
  g_ += std::clamp(target - g_, -o_.slow_down_rate_1_s * dt, o_.speed_up_rate_1_s * dt);
  g_ = std::clamp(g_, o_.min_fraction, 1.0);
  return g_;
}

}  // namespace vfreg::robot
