// The simulators: the PSM's LLC limits and lateral compliance, the MTM rendering servo_ci with
// Algorithm 1, the F/T sensor's noise and quantization, the phantom contact, the stage's velocity
// loop, and the operator model reproducing the user study's effect of a curve VF.

#include <gtest/gtest.h>

#include <cmath>

#include "scene.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/robot/control/vf_frames.hpp"
#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/sim/contact.hpp"
#include "vfreg/robot/sim/ft_sensor_sim.hpp"
#include "vfreg/robot/sim/mtm_sim.hpp"
#include "vfreg/robot/sim/operator_model.hpp"
#include "vfreg/robot/sim/psm_sim.hpp"
#include "vfreg/robot/sim/stage_sim.hpp"

namespace vfreg::robot {
namespace {

TEST(SimPsm, LlcRespectsVelocityAccelerationAndJointLimits) {
  PsmSimOptions o;
  SimPsm psm(o);
  EXPECT_TRUE(psm.capabilities().servo_jp);
  EXPECT_FALSE(psm.capabilities().servo_cv);
  EXPECT_EQ(psm.servo_cv(Twist{}), Status::not_supported);
  JointVector goal = JointVector::Zero();
  goal.head<6>() << 1.0, 0.5, 0.2, 2.0, -1.0, 1.0;
  ASSERT_EQ(psm.servo_jp(goal), Status::ok);
  Vec6 prev_v = Vec6::Zero();
  for (int i = 0; i < 3000; ++i) {
    psm.step();
    psm.read(i * psm.dt());
    const Vec6 v = psm.measured_js().velocity.head<6>();
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(v[j]), o.max_velocity[j] + 1e-9);
      ASSERT_LE(std::abs(v[j] - prev_v[j]), o.max_acceleration[j] * psm.dt() + 1e-9);
    }
    prev_v = v;
  }
  EXPECT_LT((psm.q() - goal.head<6>()).norm(), 1e-4);  // arrived
  // A goal past a limit stops at the limit; NaN is refused and the old goal kept.
  goal[2] = 0.5;
  psm.servo_jp(goal);
  for (int i = 0; i < 3000; ++i) psm.step();
  EXPECT_NEAR(psm.q()[2], psm.kinematics().joints[2].upper, 1e-9);
  goal[0] = NAN;
  EXPECT_EQ(psm.servo_jp(goal), Status::invalid);
}

TEST(SimPsm, LateralComplianceDeflectsTheTipUnseenByTheEncoders) {
  PsmSimOptions o;
  o.lateral_stiffness_N_m = 2000.0;
  SimPsm psm(o);
  psm.read(0.0);
  const Vec3 tip = psm.measured_cp().translation();
  const Vec3 shaft = tip.normalized();  // from the RCM
  const Vec3 across = shaft.unitOrthogonal();
  psm.apply_tip_force(2.0 * across + 5.0 * shaft);  // only the lateral part bends the shaft
  EXPECT_TRUE((psm.true_tip() - tip).isApprox(across * (2.0 / 2000.0), 1e-9));
  psm.read(0.001);
  EXPECT_TRUE(psm.measured_cp().translation().isApprox(tip, 1e-12));  // encoders see nothing
}

TEST(SimMtm, ServoCiIsAlgorithm1AtTheDevicesOwnRate) {
  MtmSimOptions o;
  o.initial = Vec3(0.0, 0.0, -0.002);
  SimMtm mtm(o);
  EXPECT_FALSE(mtm.capabilities().has_orientation);
  EXPECT_DOUBLE_EQ(mtm.capabilities().rate_hz, 1500.0);
  ImpedanceSpec s;
  s.enabled = true;
  s.k_neg.z() = -500.0;
  s.b_neg.z() = -2.0;
  ASSERT_EQ(mtm.servo_ci(s), Status::ok);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = mtm.measured_cp().translation(), v = mtm.measured_cv().linear;
    mtm.step(Vec3(0, 0, -0.5));  // the hand pushes down
    ASSERT_TRUE(mtm.rendered_force().isApprox(vf_force(s, p, v), 1e-12));
  }
  // Equilibrium: the hand's 0.5 N against the 500 N/m wall: 1 mm below.
  for (int i = 0; i < 15000; ++i) mtm.step(Vec3(0, 0, -0.5));
  EXPECT_NEAR(mtm.measured_cp().translation().z(), -0.001, 1e-5);
  Wrench w;
  w.force = Vec3(0.3, 0, 0);
  ASSERT_EQ(mtm.servo_cf(w), Status::ok);
  mtm.step(Vec3::Zero());
  EXPECT_TRUE(mtm.rendered_force().isApprox(w.force));
  s.R_c(0, 0) = NAN;
  EXPECT_EQ(mtm.servo_ci(s), Status::invalid);
}

TEST(SimForceSensor, NoiseBiasAndQuantizationAtTheSensorsLevels) {
  FtSensorOptions o = FtSensorOptions::gamma();
  o.force_bias_N = Vec3(0.1, 0, 0);
  SimForceSensor a(o), b(o);
  Wrench truth;
  truth.force = Vec3(0.0, 0.5, 1.0);
  a.set_true_wrench(truth);
  b.set_true_wrench(truth);
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    a.read(i * 1e-3);
    b.read(i * 1e-3);
    const Vec3 f = a.measured_cf().wrench.force;
    ASSERT_EQ(f, b.measured_cf().wrench.force);  // seeded: repeatable
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(f[k] / o.force_resolution_N, std::round(f[k] / o.force_resolution_N), 1e-9);
    sum += f;
    sum2 += f.cwiseProduct(f);
  }
  const Vec3 mean = sum / n;
  const Vec3 sd = (sum2 / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_LT((mean - (truth.force + o.force_bias_N)).norm(), 0.003);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(sd[k], std::hypot(o.force_noise_N, o.force_resolution_N / std::sqrt(12.0)), 0.003);
  EXPECT_DOUBLE_EQ(a.measured_cf().time, (n - 1) * 1e-3);
}

TEST(PhantomContact, SpringDamperNormalForceAndCoulombFriction) {
  ContactOptions o;
  o.friction = 0.3;
  const PhantomContact plane(testing::plane_through(Vec3::Zero(), Vec3::UnitZ()), o);
  EXPECT_FALSE(plane.contact(Vec3(0, 0, 0.004), Vec3::Zero()).touching);              // 1 mm clear
  const ContactState s = plane.contact(Vec3(0.01, 0, 0.002), Vec3(0.01, 0, -0.001));  // 1 mm in
  ASSERT_TRUE(s.touching);
  const double fn = 500.0 * 0.001 + 2.0 * 0.001;
  EXPECT_NEAR(s.wrench.force.z(), fn, 1e-9);
  EXPECT_NEAR(s.wrench.force.x(), -0.3 * fn * std::tanh(0.01 / o.slip_speed_m_s), 1e-9);
  EXPECT_NEAR(s.penetration_m, 0.001, 1e-12);
  // Pulling away fast never pulls the probe in.
  EXPECT_FALSE(plane.contact(Vec3(0, 0, 0.0029), Vec3(0, 0, 1.0)).touching);
  EXPECT_THROW(PhantomContact(testing::plane_through(Vec3::Zero(), Vec3::UnitZ()),
                              ContactOptions{.probe_radius_m = 0.0}),
               std::invalid_argument);
}

TEST(PhantomContact, TheGeneratorsDeformedOrganInMetres) {
  phantom::PhantomOptions po;
  po.cell_mm = 2.0;
  const phantom::Phantom ph = phantom::make_phantom(po);
  const geometry::TriangleMesh m = PhantomContact::deformed_mesh_m(ph);
  EXPECT_EQ(m.face_count(), ph.model.face_count());
  const Vec3 v = m.vertices.row(10).transpose();
  EXPECT_TRUE(v.isApprox(ph.deform(Vec3(ph.model.vertices.row(10).transpose())) * 1e-3, 1e-12));
}

TEST(SimStage, VelocityLoopTracksDespiteFriction) {
  SimStage stage;
  Twist t;
  t.linear = Vec3(0.001, -0.002, 0.0005);
  ASSERT_EQ(stage.servo_cv(t), Status::ok);
  for (int i = 0; i < 1000; ++i) stage.step();
  EXPECT_LT((stage.velocity() - t.linear).norm(), 2e-5);
  EXPECT_EQ(stage.servo_jp(JointVector::Zero()), Status::not_supported);
  // A force command with no contact accelerates along it (the loop is open there).
  Wrench w;
  w.force = Vec3(0, 0, -0.5);
  stage.servo_cf(w);
  const double z0 = stage.position().z();
  for (int i = 0; i < 200; ++i) stage.step();
  EXPECT_LT(stage.position().z(), z0 - 1e-4);
}

// The user study without people: an operator meaning to trace a VF curve aims 1.5 mm beside it
// (a perception bias) and trembles; the curve VF pulls the hand onto the curve.
TEST(OperatingState, DisabledArmsRefuseCommandsAndGoSafe) {
  SimMtm mtm;
  Wrench w;
  w.force = Vec3(1, 0, 0);
  mtm.servo_cf(w);
  mtm.disable();
  EXPECT_EQ(mtm.operating_state(), OperatingState::disabled);
  EXPECT_EQ(mtm.servo_cf(w), Status::not_ready);
  EXPECT_EQ(mtm.servo_ci(ImpedanceSpec{}), Status::not_ready);
  mtm.step(Vec3::Zero());
  EXPECT_EQ(mtm.rendered_force(), Vec3::Zero());  // no force on the hand
  mtm.enable();
  EXPECT_EQ(mtm.servo_cf(w), Status::ok);

  SimPsm psm;
  JointVector goal = JointVector::Zero();
  goal.head<6>() << 0.5, 0.3, 0.15, 0, 0, 0;
  psm.servo_jp(goal);
  for (int i = 0; i < 20; ++i) psm.step();
  psm.disable();
  EXPECT_EQ(psm.servo_jp(goal), Status::not_ready);
  const Vec6 held = psm.q();
  for (int i = 0; i < 2000; ++i) psm.step();
  EXPECT_LT((psm.q() - held).norm(), 0.02);  // braked to a stop near where it was

  SimStage stage;
  Pose target = Pose::Identity();
  target.translation() = Vec3(0.01, -0.005, 0.002);
  ASSERT_EQ(stage.servo_cp(target), Status::ok);
  for (int i = 0; i < 3000; ++i) stage.step();
  EXPECT_LT((stage.position() - target.translation()).norm(), 1e-5);  // position-controlled
  stage.disable();
  EXPECT_EQ(stage.servo_cv(Twist{}), Status::not_ready);
  EXPECT_EQ(stage.servo_cp(target), Status::not_ready);
}

TEST(OperatorModel, ACurveFixtureCutsTheTracingError) {
  const geometry::MeshClosestPoint plane(testing::plane_through(Vec3::Zero(), Vec3::UnitZ()));
  geometry::Points curve(41, 3);
  for (int i = 0; i < 41; ++i)
    curve.row(i) << -0.04 + 0.002 * i, 0.01 * std::sin(0.05 * i * 2), 0.0;
  geometry::Points intended = curve;
  intended.col(1).array() += 0.0015;
  auto run = [&](bool with_vf) {
    OperatorOptions oo;
    oo.speed_m_s = 0.01;
    OperatorModel hand(intended, oo);
    MtmSimOptions mo;
    mo.initial = intended.row(0).transpose();
    SimMtm mtm(mo);
    CurveFollowingOptions co;
    co.activation_distance_m = 0.004;
    double sum2 = 0.0;
    int n = 0;
    const double dt = mtm.dt();
    for (int i = 0; hand.finished(i * dt) == false || i % 3 != 0; ++i) {
      const double t = i * dt;
      const Vec3 p = mtm.measured_cp().translation();
      if (i % 3 == 0) {  // TeleOp at 500 Hz sets the fixture; the MTM renders it at 1.5 kHz
        mtm.servo_ci(with_vf ? curve_following(plane, curve, p, co) : ImpedanceSpec{});
      }
      mtm.step(hand.hand_force(t, p, mtm.measured_cv().linear));
      if (t > 0.5) {
        sum2 += std::pow(geometry::closest_point_on_polyline(curve, p).distance, 2);
        ++n;
      }
    }
    return std::sqrt(sum2 / n);
  };
  const double without = run(false), with = run(true);
  std::printf("tracing error RMS: %.3f mm without the curve VF, %.3f mm with it\n", without * 1e3,
              with * 1e3);
  EXPECT_GT(without, 0.0012);      // the bias shows without help
  EXPECT_LT(with, 0.6 * without);  // the VF pulls the trace onto the curve
  EXPECT_THROW(OperatorModel(curve.topRows(1)), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::robot
