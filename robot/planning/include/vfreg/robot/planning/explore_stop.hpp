#pragma once
// When an adaptive exploration stops (issue 29 item 3): once the curve's predicted error, the
// 95th percentile of its samples' confidence, is at most the target (--target-error-mm), when
// the time budget (--explore-budget-s) is spent, or when no candidate touch is predicted to gain
// anything (the region is exhausted), in that order. And what the report's explore says at the
// stop. Off the real-time threads.

#include <string_view>

#include <Eigen/Core>

namespace vfreg::robot {

enum class ExploreStopReason { none, target, budget, region_exhausted };  // none: go on

// "continue", "target", "budget", "region_exhausted".
std::string_view to_string(ExploreStopReason reason);

struct ExploreStopOptions {
  double target_error_mm = 0.5;  // the curve's predicted error (p95) to stop at
  double budget_s = 300.0;       // exploration time; inf: none
  double min_gain_mm2 = 1e-3;    // a candidate's predicted gain (Σ over samples) worth a touch
};

struct StopDecision {
  ExploreStopReason reason = ExploreStopReason::none;
  double predicted_error_mm = 0.0;  // p95 of the curve's confidence

  bool stop() const { return reason != ExploreStopReason::none; }
};

// The 95th percentile of the samples' errors (linear between order statistics), in mm.
// Throws std::invalid_argument for no samples or a NaN/Inf or negative one.
double predicted_error_mm(const Eigen::VectorXd& curve_error_m);

class ExploreStop {
 public:
  // Throws std::invalid_argument for a target or budget that is not > 0, a NaN, a gain < 0.
  explicit ExploreStop(const ExploreStopOptions& options = {});

  // elapsed_s: exploration time so far; curve_error_m: the latest version's confidence;
  // max_gain_m2: NextTouch::max_gain_m2 on that version. Throws as predicted_error_mm does, or
  // for a NaN elapsed time or gain.
  StopDecision decide(double elapsed_s, const Eigen::VectorXd& curve_error_m,
                      double max_gain_m2) const;

  const ExploreStopOptions& options() const { return o_; }

 private:
  ExploreStopOptions o_;
};

// The report's explore figures for an adaptive run (issue 29 item 3).
struct ExploreReport {
  double seconds = 0.0;             // exploration time
  int contacts = 0;                 // recorded
  double path_mm = 0.0;             // the probe's path in contact
  double predicted_error_mm = 0.0;  // at the stop
  ExploreStopReason stop_reason = ExploreStopReason::none;
};

}  // namespace vfreg::robot
