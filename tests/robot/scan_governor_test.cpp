// The scan's speed governor (scan_governor.hpp): known answers of its target, its rate limit, and
// a raster run by ScanController against a probe whose speed is capped (as the slave MLCs cap
// |ẋ_cmd| at 20 mm/s): at 30 mm/s, off, the reference runs away and the probe turns back short of
// each line's end; on, the probe reaches every end. No cycle allocates.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "vfreg/robot/planning/scan_governor.hpp"
#include "vfreg/robot/teleop/scan.hpp"

namespace vfreg::robot {
namespace {

constexpr double kDt = 0.002;  // TeleOp's period, s

TEST(ScanGovernor, ZeroErrorIsFullSpeed) {
  const ScanGovernorOptions o;
  EXPECT_DOUBLE_EQ(governor_target(0.0, 0.0, o), 1.0);
  ScanGovernor g(o);
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(g.update(0.0, 0.0, kDt), 1.0);
}

TEST(ScanGovernor, TargetIsOneMinusTheSmoothstepOfTheNormalizedError) {
  ScanGovernorOptions o;
  o.force_tolerance_N = 0.2;
  o.tracking_tolerance_m = 0.002;
  o.min_fraction = 0.2;
  o.dead_band = 0.0;
  // e = 0.5 on either error alone: S = 0.5, g* = 1 − 0.8·0.5.
  EXPECT_NEAR(governor_target(0.1, 0.0, o), 0.6, 1e-12);
  EXPECT_NEAR(governor_target(-0.1, 0.0, o), 0.6, 1e-12);  // pressing too hard counts the same
  EXPECT_NEAR(governor_target(0.0, 0.001, o), 0.6, 1e-12);
  // Both at half: e = √½, S = ½·(3 − √2) = 0.792893..., g* = 0.365685...
  EXPECT_NEAR(governor_target(0.1, 0.001, o), 1.0 - 0.8 * 0.5 * (3.0 - std::sqrt(2.0)), 1e-12);
  // Small errors barely slow it (S is flat at 0): 5 % of the tolerance costs 0.6 % of the speed.
  EXPECT_NEAR(governor_target(0.01, 0.0, o), 1.0 - 0.8 * 0.0025 * 2.9, 1e-12);
}

TEST(ScanGovernor, UnderTheDeadBandItKeepsFullSpeed) {
  ScanGovernorOptions o;
  o.min_fraction = 0.2;
  o.dead_band = 0.5;
  EXPECT_DOUBLE_EQ(governor_target(0.5 * o.force_tolerance_N, 0.0, o), 1.0);
  EXPECT_DOUBLE_EQ(governor_target(0.0, 0.4 * o.tracking_tolerance_m, o), 1.0);
  // e = 0.75: u = 0.5 between the band and the tolerance, S = 0.5.
  EXPECT_NEAR(governor_target(0.75 * o.force_tolerance_N, 0.0, o), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(governor_target(o.force_tolerance_N, 0.0, o), 0.2);
}

TEST(ScanGovernor, LargeOrNonFiniteErrorIsTheLeastSpeed) {
  ScanGovernorOptions o;
  o.min_fraction = 0.25;
  EXPECT_DOUBLE_EQ(governor_target(o.force_tolerance_N, 0.0, o), 0.25);
  EXPECT_DOUBLE_EQ(governor_target(5.0, 0.0, o), 0.25);
  EXPECT_DOUBLE_EQ(governor_target(0.0, 0.05, o), 0.25);
  EXPECT_DOUBLE_EQ(governor_target(NAN, 0.0, o), 0.25);
  EXPECT_DOUBLE_EQ(governor_target(0.0, INFINITY, o), 0.25);
  ScanGovernor g(o);
  for (int i = 0; i < 1000; ++i) g.update(5.0, 0.0, kDt);
  EXPECT_DOUBLE_EQ(g.fraction(), 0.25);
}

TEST(ScanGovernor, FallsAndRisesAtMostAtItsRates) {
  ScanGovernorOptions o;
  o.slow_down_rate_1_s = 4.0;
  o.speed_up_rate_1_s = 1.0;
  o.min_fraction = 0.2;
  ScanGovernor g(o);
  EXPECT_NEAR(g.update(1.0, 0.0, kDt), 1.0 - 4.0 * kDt, 1e-12);  // one cycle: 0.008 down
  double prev = g.fraction();
  int down = 1;
  while (g.fraction() > o.min_fraction) {
    g.update(1.0, 0.0, kDt);
    EXPECT_LE(prev - g.fraction(), 4.0 * kDt + 1e-12);
    prev = g.fraction();
    ++down;
  }
  EXPECT_EQ(down, 100);            // 0.8 at 4 /s: 0.2 s
  for (int i = 0; i < 250; ++i) {  // 0.5 s without error: up by 0.5
    g.update(0.0, 0.0, kDt);
    EXPECT_LE(g.fraction() - prev, 1.0 * kDt + 1e-12);
    prev = g.fraction();
  }
  EXPECT_NEAR(g.fraction(), 0.7, 1e-9);
  EXPECT_DOUBLE_EQ(g.update(0.0, 0.0, 0.0), g.fraction());  // no time, no change
}

TEST(ScanGovernor, OffIsAlwaysFullSpeed) {
  ScanGovernorOptions o;
  o.enabled = false;
  ScanGovernor g(o);
  EXPECT_DOUBLE_EQ(g.update(10.0, 1.0, kDt), 1.0);
}

TEST(ScanGovernor, BadOptionsNameTheirField) {
  auto message = [](auto spoil) {
    ScanGovernorOptions o;
    spoil(o);
    try {
      validate(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message([](auto& o) { o.force_tolerance_N = 0.0; }).find("force_tolerance_N"),
            std::string::npos);
  EXPECT_NE(message([](auto& o) { o.tracking_tolerance_m = NAN; }).find("tracking_tolerance_m"),
            std::string::npos);
  EXPECT_NE(message([](auto& o) { o.min_fraction = 0.0; }).find("min_fraction"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.min_fraction = 1.5; }).find("min_fraction"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.dead_band = 1.0; }).find("dead_band"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.dead_band = -0.1; }).find("dead_band"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.slow_down_rate_1_s = -1; }).find("slow_down_rate_1_s"),
            std::string::npos);
  EXPECT_NE(message([](auto& o) { o.speed_up_rate_1_s = 0; }).find("speed_up_rate_1_s"),
            std::string::npos);
  EXPECT_EQ(message([](auto&) {}), "accepted");
}

// A probe on the plane z = 0 under ideal force control (it sits on the surface at the commanded
// force) whose tangential motion follows ẋ = K·(x_des − x) + ẋ_ff capped at 20 mm/s, the slave
// MLCs' cap: the limit a 30 mm/s reference outruns.
struct ScanRun {
  std::vector<double> line_end_gap_m;  // per line: how far short of its end the probe turned
  double max_lag_m = 0.0;              // tangential |x_ref − x| over the raster
  double raster_s = 0.0, plan_s = 0.0;
  bool done = false;
  std::size_t allocations = 0;
};

ScanRun run_scan(bool governed, double speed_m_s) {
  geometry::Points refs(4, 3);
  refs << 0, 0, 0, 0.06, 0, 0, 0.06, 0.02, 0, 0, 0.02, 0;  // 3 lines of 60 mm, 6.7 mm apart
  RasterOptions ro;
  ro.line_spacing_m = 0.008;
  ro.speed_m_s = speed_m_s;
  ScanOptions so;
  so.stiffness_N_m = 500.0;
  so.governor.enabled = governed;
  ScanController scan(plan_raster(refs, ro), 0.0, so);
  const RasterPlan& plan = scan.plan();
  SlaveState s;
  s.p = Vec3(0.0, 0.0, 0.005);
  ScanRun r;
  r.plan_s = plan.duration();
  const int lines = static_cast<int>(plan.P_xy.rows() - 1) / 2;
  std::vector<double> reach(lines, 0.0);  // the probe's furthest travel along each line
  ContactSample sample;
  bool recorded = false;
  vfreg::testing::AllocationScope scope;
  scan.start(s, 0.0);
  for (int i = 0; i < 60000 && !scan.done(); ++i) {
    const double t = i * kDt;
    const SlaveCommand c = scan.update(s, t, &sample, &recorded);
    Vec3 v = 5.0 * (c.x_des - s.p) + c.x_dot_ff;
    v.z() = c.n.squaredNorm() > 0.5 ? -0.005 : v.z();  // pressing: down onto the surface
    if (v.norm() > 0.02) v *= 0.02 / v.norm();
    s.p += v * kDt;
    s.p.z() = std::max(s.p.z(), 0.0);
    s.contact.in_contact = s.p.z() <= 0.0 && c.n.squaredNorm() > 0.5;
    s.contact.force_N = s.contact.in_contact ? c.force_N : 0.0;
    s.contact.normal = s.contact.in_contact ? Vec3(Vec3::UnitZ()) : Vec3(Vec3::Zero());
    s.contact.point = s.p;
    s.force = s.contact.force_N * Vec3::UnitZ();
    if (scan.phase() != ScanPhase::raster) continue;
    const Eigen::Vector2d ref = plan.at(scan.plan_time());
    r.max_lag_m = std::max(r.max_lag_m, (ref - s.p.head<2>()).norm());
    for (int k = 0; k < lines; ++k) {  // on line k: within 1 mm of its y
      const Eigen::Vector2d a = plan.P_xy.row(1 + 2 * k), b = plan.P_xy.row(2 + 2 * k);
      if (std::abs(s.p.y() - a.y()) > 0.001) continue;
      reach[k] = std::max(reach[k], (s.p.head<2>() - a).dot((b - a).normalized()));
    }
  }
  r.allocations = scope.count();
  r.done = scan.done();
  r.raster_s = scan.raster_s();
  for (int k = 0; k < lines; ++k) {
    const double length = (plan.P_xy.row(2 + 2 * k) - plan.P_xy.row(1 + 2 * k)).norm();
    r.line_end_gap_m.push_back(length - reach[k]);
  }
  return r;
}

TEST(ScanGovernor, At30mmPerSecondTheProbeReachesEveryLinesEnd) {
  const ScanRun off = run_scan(false, 0.03), on = run_scan(true, 0.03);
  for (std::size_t k = 0; k < on.line_end_gap_m.size(); ++k)
    std::printf("line %zu: %.2f mm short off, %.2f mm on\n", k, off.line_end_gap_m[k] * 1e3,
                on.line_end_gap_m[k] * 1e3);
  std::printf("raster %.2f s off, %.2f s on (plan %.2f s); lag at most %.2f mm off, %.2f mm on\n",
              off.raster_s, on.raster_s, on.plan_s, off.max_lag_m * 1e3, on.max_lag_m * 1e3);
  ASSERT_TRUE(off.done && on.done);
  ASSERT_EQ(on.line_end_gap_m.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_GT(off.line_end_gap_m[k], 0.01) << k;  // off: turned back over 10 mm short
    EXPECT_LT(on.line_end_gap_m[k], 0.0015) << k;
  }
  EXPECT_GT(off.max_lag_m, 0.015);
  EXPECT_LT(on.max_lag_m, 0.002);     // never further ahead than the tracking tolerance
  EXPECT_GT(on.raster_s, on.plan_s);  // it pays in time: about the speed cap's 20 mm/s
  EXPECT_LT(on.raster_s, 1.8 * on.plan_s);
  EXPECT_EQ(on.allocations, 0u);
  EXPECT_EQ(off.allocations, 0u);
}

TEST(ScanGovernor, WithinTheSlavesReachItCostsLittleTime) {
  const ScanRun off = run_scan(false, 0.01), on = run_scan(true, 0.01);
  std::printf("10 mm/s: raster %.2f s off, %.2f s on (plan %.2f s)\n", off.raster_s, on.raster_s,
              on.plan_s);
  ASSERT_TRUE(off.done && on.done);
  for (std::size_t k = 0; k < on.line_end_gap_m.size(); ++k)
    EXPECT_LT(on.line_end_gap_m[k], 0.0015) << k;
  EXPECT_LT(on.raster_s, 1.1 * on.plan_s);
}

}  // namespace
}  // namespace vfreg::robot
