// PSM kinematics from the dVRK table: Jacobian against finite differences, the remote centre of
// motion, limits; resolved rates: tracking, damping near singularities, joint limits.

#include <gtest/gtest.h>

#include <random>

#include "vfreg/robot/control/mtm_kinematics.hpp"
#include "vfreg/robot/control/resolved_rates.hpp"

namespace vfreg::robot {
namespace {

Vec6 random_q(std::mt19937& rng, const PsmKinematics& k, double shrink = 0.8) {
  Vec6 q;
  for (int i = 0; i < 6; ++i) {
    const double mid = 0.5 * (k.joints[i].lower + k.joints[i].upper);
    const double half = 0.5 * (k.joints[i].upper - k.joints[i].lower) * shrink;
    q[i] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
  }
  return q;
}

// The dVRK's own stream (sawIntuitiveResearchKit share/socket-streamer/README.md): an MTM at all
// joints zero reports measured_cp translation (-1.34e-6, -0.36450, -0.12880) m and rotation
// rows (0, 1, 0), (0, 0, 1), (1, 0, 0) — a2 + d4 and a3 of the table.
TEST(MtmKinematics, ZeroJointsGiveThePoseTheConsoleStreams) {
  const MtmKinematics k = MtmKinematics::mtm_right();
  const Pose T = k.forward(Vec7::Zero());
  EXPECT_NEAR((T.translation() - Vec3(0.0, -0.3645, -0.1288)).norm(), 0.0, 1e-5);
  Mat3 R;
  R << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  EXPECT_NEAR((T.linear() - R).cwiseAbs().maxCoeff(), 0.0, 1e-5);
}

TEST(MtmKinematics, PositionJacobianMatchesFiniteDifferences) {
  const MtmKinematics k = MtmKinematics::mtm_right();
  Vec7 q;
  q << -0.3, 0.4, -0.2, 1.0, 0.5, 0.3, -1.2;
  Pose T;
  const Jacobian3x7 J = k.position_jacobian(q, &T);
  EXPECT_NEAR((T.translation() - k.forward(q).translation()).norm(), 0.0, 1e-12);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    Vec7 a = q, b = q;
    a[i] += h;
    b[i] -= h;
    const Vec3 fd = (k.forward(a).translation() - k.forward(b).translation()) / (2 * h);
    EXPECT_NEAR((J.col(i) - fd).norm(), 0.0, 1e-8) << "joint " << i + 1;
  }
  // The roll joint moves nothing at the gimbal's centre.
  EXPECT_NEAR(J.col(6).norm(), 0.0, 1e-12);
}

TEST(PsmKinematics, JacobianMatchesFiniteDifferences) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec6 q = random_q(rng, k);
    const Jacobian6 J = k.jacobian(q);
    const Pose T = k.forward(q);
    const double h = 1e-7;
    for (int i = 0; i < 6; ++i) {
      Vec6 qh = q;
      qh[i] += h;
      const Pose Th = k.forward(qh);
      const Vec3 dp = (Th.translation() - T.translation()) / h;
      const Eigen::AngleAxisd dR(Th.linear() * T.linear().transpose());
      const Vec3 dw = dR.angle() * dR.axis() / h;
      EXPECT_LT((dp - J.col(i).head<3>()).norm(), 1e-5) << "joint " << i;
      EXPECT_LT((dw - J.col(i).tail<3>()).norm(), 1e-5) << "joint " << i;
    }
  }
}

TEST(PsmKinematics, TheShaftPivotsAboutTheRemoteCentre) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    Vec6 q = random_q(rng, k);
    q.tail<3>().setZero();  // wrist straight: the tip sits on the shaft's line
    const Vec3 p = k.forward(q).translation();
    // Inserting further moves the tip along the line through the RCM (the origin), 1:1.
    const Jacobian6 J = k.jacobian(q);
    EXPECT_NEAR(J.col(2).head<3>().norm(), 1.0, 1e-12);
    EXPECT_GT(std::abs(J.col(2).head<3>().normalized().dot(p.normalized())), 1.0 - 1e-9);
  }
  // Joint 3 at its offset (q3 = 0.4318 - 0.4162 puts the wrist at the RCM): distance grows 1:1.
  Vec6 q = Vec6::Zero();
  q[2] = 0.10;
  const double d1 = k.forward(q).translation().norm();
  q[2] = 0.15;
  EXPECT_NEAR(k.forward(q).translation().norm() - d1, 0.05, 1e-9);
  EXPECT_TRUE(k.within_limits(q));
  q[2] = 0.3;
  EXPECT_FALSE(k.within_limits(q));
}

TEST(ResolvedRates, TracksATwistAwayFromSingularities) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.2, -0.1, 0.12, 0.3, 0.2, -0.2;
  Twist t;
  t.linear = Vec3(0.004, -0.002, 0.003);
  t.angular = Vec3(0.1, 0.0, -0.05);
  const ResolvedRateResult r = resolved_rates(k, q, t, 0.001);
  const Vec6 x = k.jacobian(q) * r.q_dot;
  EXPECT_LT((x.head<3>() - t.linear).norm(), 1e-6);
  EXPECT_LT((x.tail<3>() - t.angular).norm(), 1e-4);
  EXPECT_EQ(r.damping, 0.0);
  EXPECT_EQ(r.locked_joints, 0);
}

TEST(ResolvedRates, DampsNearASingularityAndStaysBounded) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.1, 0.1, 0.0157, 0.0, 0.0, 0.0;  // wrist at the RCM: the pivot cannot translate the tip
  Twist t;
  t.linear = Vec3(0.01, 0.0, 0.0);
  ResolvedRateOptions o;
  o.position_only = true;
  const ResolvedRateResult r = resolved_rates(k, q, t, 0.001, o);
  EXPECT_GT(r.damping, 0.0);
  EXPECT_TRUE(r.q_dot.allFinite());
  EXPECT_LE(r.q_dot.cwiseAbs().maxCoeff(), o.max_joint_velocity.maxCoeff() + 1e-12);
}

TEST(ResolvedRates, LocksAJointAtItsLimitAndScalesToVelocityLimits) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.2, -0.1, 0.2399, 0.3, 0.2, -0.2;  // insertion at its upper limit
  Twist t;
  t.linear = k.jacobian(q).col(2).head<3>() * 0.01;  // "insert further"
  ResolvedRateOptions o;
  o.position_only = true;
  const ResolvedRateResult r = resolved_rates(k, q, t, 0.001, o);
  EXPECT_GE(r.locked_joints, 1);
  EXPECT_EQ(r.q_dot[2], 0.0);
  EXPECT_LE(q[2] + r.q_dot[2] * 0.001, k.joints[2].upper);
  // A fast request is scaled down as a whole: the direction stays.
  q[2] = 0.12;
  t.linear = Vec3(1.0, 0.5, -0.2);
  const ResolvedRateResult fast = resolved_rates(k, q, t, 0.001, o);
  EXPECT_LT(fast.scale, 1.0);
  const Vec3 x = (k.jacobian(q) * fast.q_dot).head<3>();
  EXPECT_GT(x.normalized().dot(t.linear.normalized()), 0.999);
  Twist bad;
  bad.linear = Vec3(NAN, 0, 0);
  EXPECT_EQ(resolved_rates(k, q, bad, 0.001).q_dot, Vec6::Zero());
}

}  // namespace
}  // namespace vfreg::robot
