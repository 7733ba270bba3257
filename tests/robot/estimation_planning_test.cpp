// Contact normal estimation (section 3.1), the raster planner (section 3.3) and the wrist
// optimizer (eq. 2).

#include <gtest/gtest.h>

#include <random>

#include "vfreg/robot/estimation/contact_estimator.hpp"
#include "vfreg/robot/planning/raster.hpp"
#include "vfreg/robot/planning/wrist_optimizer.hpp"

namespace vfreg::robot {
namespace {

double degrees(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(ContactEstimator, NormalWithin2DegreesAfter30SamplesAt1N) {
  const Vec3 n = Vec3(0.2, -0.3, 0.93).normalized();
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0 / 40.0);  // Gamma-level noise per axis
  for (int trial = 0; trial < 20; ++trial) {
    ContactEstimator est;
    ContactEstimate e;
    for (int i = 0; i < ContactEstimator::kWindow; ++i)
      e = est.update(1.0 * n + Vec3(noise(rng), noise(rng), noise(rng)), Vec3(0, 0, 0.01),
                     Vec3::Zero());
    ASSERT_TRUE(e.in_contact);
    EXPECT_EQ(e.samples, 30);
    EXPECT_LT(degrees(e.normal, n), 2.0) << "trial " << trial;
    EXPECT_TRUE(e.point.isApprox(Vec3(0, 0, 0.01) - e.normal * 0.003, 1e-12));  // x_EE − n̂·r
  }
}

TEST(ContactEstimator, ContactHasHysteresisAndFrictionCompensationRemovesDrag) {
  ContactEstimatorOptions o;
  ContactEstimator est(o);
  auto feed = [&](const Vec3& f, const Vec3& v, int n) {
    for (int i = 0; i < n; ++i) est.update(f, Vec3::Zero(), v);
    return est.estimate();
  };
  EXPECT_FALSE(feed(Vec3(0, 0, 0.1), Vec3::Zero(), 30).in_contact);  // under contact_on
  EXPECT_TRUE(feed(Vec3(0, 0, 0.2), Vec3::Zero(), 30).in_contact);
  EXPECT_TRUE(feed(Vec3(0, 0, 0.1), Vec3::Zero(), 30).in_contact);  // above contact_off: stays
  EXPECT_FALSE(feed(Vec3(0, 0, 0.05), Vec3::Zero(), 30).in_contact);
  // Friction drags against the motion (+x): tilts the raw estimate, not the compensated one.
  const Vec3 sensed(-0.3, 0.0, 1.0);  // 1 N normal + 0.3 N drag
  ContactEstimator raw;
  o.friction_compensation = true;
  ContactEstimator comp(o);
  for (int i = 0; i < 30; ++i) {
    raw.update(sensed, Vec3::Zero(), Vec3(0.004, 0, 0));
    comp.update(sensed, Vec3::Zero(), Vec3(0.004, 0, 0));
  }
  EXPECT_GT(degrees(raw.estimate().normal, Vec3::UnitZ()), 15.0);
  EXPECT_LT(degrees(comp.estimate().normal, Vec3::UnitZ()), 1e-6);
  // A NaN sample is dropped, not averaged.
  comp.update(Vec3(NAN, 0, 0), Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(comp.estimate().normal.allFinite());
}

TEST(Raster, CoversThePolygonAtTheSpacingAtConstantSpeed) {
  geometry::Points refs(5, 3);
  refs << 0.00, 0.00, 0.03,  // the start (its z is ignored)
      0.06, -0.01, 0.02,     //
      0.07, 0.04, 0.01,      //
      0.01, 0.05, 0.02,      //
      0.03, 0.02, 0.05;      // inside: not a corner
  RasterOptions o;
  o.line_spacing_m = 0.004;
  o.speed_m_s = 0.001;
  const RasterPlan plan = plan_raster(refs, o);
  EXPECT_EQ(plan.polygon.rows(), 4);
  EXPECT_TRUE(plan.P_xy.row(0).isApprox(refs.row(0).leftCols<2>()));  // starts at the start
  // Every point inside the polygon is within spacing/2 of the path (sampled densely).
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.01, 0.08);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    bool in = true;
    for (Eigen::Index j = 0; j < plan.polygon.rows(); ++j) {
      const Eigen::Vector2d a = plan.polygon.row(j),
                            b = plan.polygon.row((j + 1) % plan.polygon.rows());
      in = in && ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) >= 0.0;
    }
    if (!in) continue;
    ++inside;
    double best = 1e9;
    for (double t = 0.0; t <= plan.duration(); t += 0.05)
      best = std::min(best, (plan.at(t) - p).norm());
    EXPECT_LE(best, o.line_spacing_m / 2 + 1e-4) << p.transpose();
  }
  EXPECT_GT(inside, 300);
  // Neighbouring lines at most the spacing apart; constant speed along the path.
  for (Eigen::Index i = 3; i + 1 < plan.P_xy.rows(); i += 2)
    EXPECT_LE(std::abs(plan.P_xy(i, 1) - plan.P_xy(i - 2, 1)), o.line_spacing_m + 1e-12);
  for (double t = 0.5; t < plan.duration() - 0.5; t += 7.3) {
    EXPECT_NEAR((plan.at(t + 0.01) - plan.at(t)).norm() / 0.01, o.speed_m_s, 1e-6);
    EXPECT_NEAR(plan.velocity(t).norm(), o.speed_m_s, 1e-12);
  }
  EXPECT_THROW(plan_raster(refs.topRows(2), o), std::invalid_argument);
  geometry::Points line(3, 3);
  line << 0, 0, 0, 1, 1, 0, 2, 2, 0;
  EXPECT_THROW(plan_raster(line, o), std::invalid_argument);
}

TEST(WristOptimizer, ReachesGammaAndPhiZeroWhereReachable) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q0;
  q0 << 0.1, -0.1, 0.13, 0.0, 0.0, 0.0;
  const Pose T0 = k.forward(q0);
  // A surface normal 25° off the probe's current axis: reachable with the wrist.
  const Vec3 z0 = T0.linear().col(2);
  const Vec3 n = -(Eigen::AngleAxisd(25 * M_PI / 180, z0.unitOrthogonal()) * z0);
  const Vec3 motion = n.unitOrthogonal();
  const WristResult r = optimize_wrist(k, q0, T0.translation(), n, motion);
  EXPECT_LT(r.gamma * 180 / M_PI, 1.0);
  EXPECT_LT(r.phi * 180 / M_PI, 1.0);
  EXPECT_NEAR(r.objective, 2.0, 1e-3);
  EXPECT_LT(r.position_error_m, 1e-5);  // the tip stayed where it was commanded
  EXPECT_TRUE(k.within_limits(r.q));
}

TEST(WristOptimizer, FallsBackToTheBestReachable) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q0;
  q0 << 0.1, -0.1, 0.13, 0.0, 0.0, 0.0;
  const Pose T0 = k.forward(q0);
  const Vec3 z0 = T0.linear().col(2);
  const Vec3 n = z0;  // the normal along the probe: facing it needs a half turn of the wrist
  const WristResult start = wrist_objective(T0.linear(), n, n.unitOrthogonal());
  const WristResult r = optimize_wrist(k, q0, T0.translation(), n, n.unitOrthogonal());
  EXPECT_TRUE(k.within_limits(r.q));
  EXPECT_GT(r.objective, start.objective + 0.5);  // much better than where it started
  EXPECT_LT(r.position_error_m, 1e-4);
  EXPECT_GT(r.gamma, 0.1);  // but not there: out of reach
}

}  // namespace
}  // namespace vfreg::robot
