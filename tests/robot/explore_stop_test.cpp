// The adaptive exploration's stop rule (explore_stop.hpp): the p95 it reports, each reason
// (target, budget, region exhausted, go on) and their order, the names the report uses, bad input.

#include "vfreg/robot/planning/explore_stop.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace vfreg::robot {
namespace {

TEST(ExploreStop, ThePredictedErrorIsThe95thPercentileOfTheSamples) {
  // 0.00, 0.01, ..., 0.40 mm: at 0.95 · 40 = 38, 0.38 mm.
  const Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(41, 0.0, 0.4e-3);
  EXPECT_NEAR(predicted_error_mm(e), 0.38, 1e-12);
  // Between order statistics, linearly: 0.95 · 3 = 2.85 of (1, 2, 3, 10) mm.
  Eigen::VectorXd four(4);
  four << 3e-3, 1e-3, 10e-3, 2e-3;
  EXPECT_NEAR(predicted_error_mm(four), 3.0 + 0.85 * 7.0, 1e-12);
  EXPECT_NEAR(predicted_error_mm(Eigen::VectorXd::Constant(1, 0.7e-3)), 0.7, 1e-12);
}

TEST(ExploreStop, AllUnderTheTargetStopsOnTheTargetWithItsP95) {
  const ExploreStop stop;  // 0.5 mm
  const Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(41, 0.0, 0.4e-3);
  const StopDecision d = stop.decide(10.0, e, 1.0);
  EXPECT_EQ(d.reason, ExploreStopReason::target);
  EXPECT_TRUE(d.stop());
  EXPECT_NEAR(d.predicted_error_mm, 0.38, 1e-12);
  // The target wins over a spent budget and an exhausted region.
  EXPECT_EQ(stop.decide(1e6, e, 0.0).reason, ExploreStopReason::target);
}

TEST(ExploreStop, ASpentBudgetStopsOnTheBudget) {
  ExploreStopOptions o;
  o.budget_s = 60.0;
  const ExploreStop stop(o);
  const Eigen::VectorXd e = Eigen::VectorXd::Constant(20, 2e-3);
  EXPECT_EQ(stop.decide(59.9, e, 1e-6).reason, ExploreStopReason::none);
  const StopDecision d = stop.decide(60.0, e, 1e-6);
  EXPECT_EQ(d.reason, ExploreStopReason::budget);
  EXPECT_NEAR(d.predicted_error_mm, 2.0, 1e-12);
  EXPECT_EQ(stop.decide(61.0, e, 0.0).reason, ExploreStopReason::budget);  // before an exhausted region
}

TEST(ExploreStop, NoCandidateWorthATouchExhaustsTheRegion) {
  const ExploreStop stop;  // min gain 1e-3 mm² = 1e-9 m²
  const Eigen::VectorXd e = Eigen::VectorXd::Constant(20, 2e-3);
  EXPECT_EQ(stop.decide(1.0, e, 0.0).reason, ExploreStopReason::region_exhausted);
  EXPECT_EQ(stop.decide(1.0, e, 0.9e-9).reason, ExploreStopReason::region_exhausted);
  EXPECT_EQ(stop.decide(1.0, e, 1.1e-9).reason, ExploreStopReason::none);
  EXPECT_FALSE(stop.decide(1.0, e, 1.1e-9).stop());
  ExploreStopOptions none;
  none.budget_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ExploreStop(none).decide(1e9, e, 1e-6).reason, ExploreStopReason::none);
}

TEST(ExploreStop, TheReportNamesItsReasons) {
  EXPECT_EQ(to_string(ExploreStopReason::target), "target");
  EXPECT_EQ(to_string(ExploreStopReason::budget), "budget");
  EXPECT_EQ(to_string(ExploreStopReason::region_exhausted), "region_exhausted");
  EXPECT_EQ(to_string(ExploreStopReason::none), "continue");
  const ExploreReport r;
  EXPECT_EQ(r.stop_reason, ExploreStopReason::none);
}

TEST(ExploreStop, RefusesBadInput) {
  ExploreStopOptions o;
  o.target_error_mm = 0.0;
  EXPECT_THROW(ExploreStop{o}, std::invalid_argument);
  o = {}, o.budget_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ExploreStop{o}, std::invalid_argument);
  o = {}, o.min_gain_mm2 = -1.0;
  EXPECT_THROW(ExploreStop{o}, std::invalid_argument);
  const ExploreStop stop;
  EXPECT_THROW(stop.decide(1.0, Eigen::VectorXd(), 1.0), std::invalid_argument);
  Eigen::VectorXd e = Eigen::VectorXd::Constant(3, 1e-3);
  e[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(stop.decide(1.0, e, 1.0), std::invalid_argument);
  e[1] = -1e-3;
  EXPECT_THROW(predicted_error_mm(e), std::invalid_argument);
  e[1] = 1e-3;
  EXPECT_THROW(stop.decide(std::numeric_limits<double>::quiet_NaN(), e, 1.0),
               std::invalid_argument);
  EXPECT_THROW(stop.decide(1.0, e, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::robot
