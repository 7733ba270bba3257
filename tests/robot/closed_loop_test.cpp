// Closed-loop force-controlled exploration (section 3, Figs. 4-5 and 9): the Cartesian stage and
// the PSM hold 0.7 N on a tilted plane while moving at their scan speeds, with the contact normal
// estimated from the simulated F/T sensor; and no control cycle allocates.

#include <gtest/gtest.h>

#include "scene.hpp"
#include "support/allocation_counter.hpp"
#include "vfreg/robot/control/cartesian_mlc.hpp"
#include "vfreg/robot/control/psm_mlc.hpp"
#include "vfreg/robot/control/resolved_rates.hpp"
#include "vfreg/robot/control/vf_frames.hpp"
#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/estimation/contact_estimator.hpp"
#include "vfreg/robot/planning/raster.hpp"
#include "vfreg/robot/planning/wrist_optimizer.hpp"
#include "vfreg/robot/sim/contact.hpp"
#include "vfreg/robot/sim/ft_sensor_sim.hpp"
#include "vfreg/robot/sim/mtm_sim.hpp"
#include "vfreg/robot/sim/operator_model.hpp"
#include "vfreg/robot/sim/psm_sim.hpp"
#include "vfreg/robot/sim/stage_sim.hpp"

namespace vfreg::robot {
namespace {

constexpr double kForce = 0.7;  // N, the exploration's contact force
const Vec3 kNormal = Vec3(-std::sin(15 * M_PI / 180), 0.0, std::cos(15 * M_PI / 180));

struct Record {
  double max_error = 0.0, mean_force = 0.0, distance = 0.0;
  int samples = 0;
  std::size_t allocations = 0;
};

// The stage's exploration loop: sensor, estimator and stage at 1 kHz, the MLC at 500 Hz.
Record run_stage(double seconds) {
  const Vec3 surface_point(0.0, 0.0, 0.0);
  const PhantomContact plane(testing::plane_through(surface_point, kNormal));
  StageSimOptions so;
  so.initial = surface_point + kNormal * (plane.options().probe_radius_m + 0.0005);  // 0.5 mm clear
  SimStage stage(so);
  SimForceSensor sensor(FtSensorOptions::nano17());
  ContactEstimator estimator;
  CartesianMlc mlc;
  const double dt = stage.dt(), speed = 0.001;  // 1 mm/s (section 3.3)
  const Vec3 start = stage.position();
  Record r;
  double sum = 0.0;
  vfreg::testing::AllocationScope scope;
  for (int i = 0; i * dt < seconds; ++i) {
    const double t = i * dt;
    const ContactState c = plane.contact(stage.position(), stage.velocity());
    stage.apply_tip_force(c.wrench.force);
    sensor.set_true_wrench(c.wrench);
    sensor.read(t);
    stage.read(t);
    const Vec3 x = stage.measured_cp().translation();
    const ContactEstimate& e =
        estimator.update(sensor.measured_cf().wrench.force, x, stage.measured_cv().linear);
    if (i % 2 == 0) {  // MLC at 500 Hz: P_XY at 1 mm/s, Z from the robot (section 3.3)
      HybridCommand cmd;
      cmd.x_des = Vec3(start.x() + speed * t, start.y(), x.z());
      cmd.x_dot_ff = Vec3(speed, 0.0, 0.0);
      cmd.n = e.in_contact ? e.normal : Vec3::UnitZ();
      cmd.force_N = kForce;
      const CartesianMlcOutput out =
          mlc.update(cmd, x, sensor.measured_cf().wrench.force, e.in_contact, 2 * dt);
      Twist v;
      v.linear = out.velocity;
      Wrench w;
      w.force = out.force;
      stage.servo_cv(v);
      stage.servo_cf(w);
    }
    stage.write(t);
    stage.step();
    if (t > 2.0) {  // after touching down and settling
      const double f = kNormal.dot(c.wrench.force);
      r.max_error = std::max(r.max_error, std::abs(f - kForce));
      sum += f;
      ++r.samples;
    }
  }
  r.allocations = scope.count();
  r.mean_force = sum / std::max(1, r.samples);
  r.distance = (stage.position() - start).norm();
  return r;
}

TEST(ClosedLoop, CartesianStageHolds07NOnATiltedPlaneAt1mmPerSecond) {
  const Record r = run_stage(12.0);
  std::printf("stage: contact force %.4f N mean, %.4f N worst error, %.1f mm moved\n", r.mean_force,
              r.max_error, r.distance * 1e3);
  EXPECT_LT(r.max_error, 0.1) << "mean " << r.mean_force;
  EXPECT_NEAR(r.mean_force, kForce, 0.02);
  EXPECT_NEAR(r.distance, 0.012, 0.002);  // it kept moving along the slope
  EXPECT_EQ(r.allocations, 0u);
}

// The PSM's loop: LLC and sensor at 1 kHz, the admittance MLC (Fig. 4) and resolved rates at
// 500 Hz, the wrist held at its start orientation.
Record run_psm(double seconds, double lateral_stiffness = 0.0, double* tip_error = nullptr) {
  PsmSimOptions po;
  po.lateral_stiffness_N_m = lateral_stiffness;
  SimPsm psm(po);
  psm.read(0.0);
  const Pose T0 = psm.measured_cp();
  // The plane faces the probe: its normal 15° off the tool axis, 0.5 mm below the ball.
  const Vec3 axis = -T0.linear().col(2);
  const Vec3 n = Eigen::AngleAxisd(15 * M_PI / 180, axis.unitOrthogonal()) * axis;
  const ContactOptions co;
  const Vec3 surface_point = T0.translation() - n * (co.probe_radius_m + 0.0005);
  const PhantomContact plane(testing::plane_through(surface_point, n), co);
  SimForceSensor sensor(FtSensorOptions::gamma());
  ContactEstimator estimator;
  PsmMlc mlc(psm.kinematics(), psm.q());
  const double dt = psm.dt(), speed = 0.004;  // 4 mm/s (section 3.3)
  const Vec3 direction = n.unitOrthogonal();
  const Vec3 start = T0.translation();
  Record r;
  double sum = 0.0, worst_tip = 0.0;
  vfreg::testing::AllocationScope scope;
  for (int i = 0; i * dt < seconds; ++i) {
    const double t = i * dt;
    const Vec3 tip = psm.true_tip();
    const ContactState c = plane.contact(tip, psm.true_tip_velocity());
    psm.apply_tip_force(c.wrench.force);
    sensor.set_true_wrench(c.wrench);
    sensor.read(t);
    psm.read(t);
    const Pose T = psm.measured_cp();
    const ContactEstimate& e = estimator.update(sensor.measured_cf().wrench.force, T.translation(),
                                                psm.measured_cv().linear);
    if (i % 2 == 0) {
      PsmAdmittanceInput in;
      in.command.x_des = start + direction * speed * t;
      in.command.x_dot_ff = direction * speed;
      in.command.n = e.in_contact ? e.normal : n;
      in.command.force_N = kForce;
      in.T_base_tip = T;
      in.f_sensed = sensor.measured_cf().wrench.force;
      in.hold_orientation = true;
      in.R_des = T0.linear();
      JointVector goal = JointVector::Zero();
      goal.head<6>() = mlc.update(in, psm.measured_js().position.head<6>(), 2 * dt);
      psm.servo_jp(goal);
    }
    if (t > 2.0) {
      const double f = n.dot(c.wrench.force);
      r.max_error = std::max(r.max_error, std::abs(f - kForce));
      sum += f;
      ++r.samples;
      worst_tip = std::max(worst_tip, (T.translation() - tip).norm());
    }
    psm.write(t);
    psm.step();
  }
  r.allocations = scope.count();
  r.mean_force = sum / std::max(1, r.samples);
  r.distance = (psm.measured_cp().translation() - start).norm();
  if (tip_error) *tip_error = worst_tip;
  return r;
}

TEST(ClosedLoop, PsmHolds07NOnATiltedPlaneAt4mmPerSecond) {
  const Record r = run_psm(8.0);
  std::printf("psm: contact force %.4f N mean, %.4f N worst error, %.1f mm moved\n", r.mean_force,
              r.max_error, r.distance * 1e3);
  EXPECT_LT(r.max_error, 0.1) << "mean " << r.mean_force << " distance " << r.distance;
  EXPECT_NEAR(r.mean_force, kForce, 0.02);
  EXPECT_NEAR(r.distance, 0.032, 0.003);
  EXPECT_EQ(r.allocations, 0u);
}

TEST(ClosedLoop, PsmLateralComplianceShowsAsAnUnseenTipError) {
  double rigid = 0.0, compliant = 0.0;
  run_psm(4.0, 0.0, &rigid);
  const Record r = run_psm(4.0, 500.0, &compliant);
  std::printf("psm tip error unseen by the encoders: %.3f mm (shaft 500 N/m), %.2g mm (rigid)\n",
              compliant * 1e3, rigid * 1e3);
  EXPECT_LT(rigid, 1e-9);
  EXPECT_GT(compliant, 1e-4);  // the encoders' tip is off by the shaft's bending
  EXPECT_LT(r.max_error, 0.15);
}

// Every other per-cycle call, counted on its own: the master side, planning, estimation.
TEST(RealTime, NoCycleAllocates) {
  const geometry::MeshClosestPoint plane(testing::plane_through(Vec3::Zero(), Vec3::UnitZ()));
  geometry::Points curve(21, 3);
  for (int i = 0; i < 21; ++i) curve.row(i) << -0.04 + 0.004 * i, 0.0, 0.0;
  OperatorModel hand(curve);
  SimMtm mtm;
  geometry::Points refs(4, 3);
  refs << 0, 0, 0, 0.05, 0, 0, 0.05, 0.04, 0, 0, 0.04, 0;
  const RasterPlan plan = plan_raster(refs);
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.1, -0.1, 0.13, 0, 0, 0;
  const Pose T = k.forward(q);
  ContactEstimator estimator;
  vfreg::testing::AllocationScope scope;
  double checksum = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double t = i / 1500.0;
    const Vec3 p = mtm.measured_cp().translation();
    const std::array<ImpedanceSpec, 2> specs = {surface_following(plane, p),
                                                curve_following(plane, curve, p)};
    mtm.servo_ci(specs[0]);
    mtm.step(hand.hand_force(t, p, mtm.measured_cv().linear));
    checksum += vf_force_sum(specs, p, mtm.measured_cv().linear).norm();
    checksum += plan.at(t * 100).norm() + plan.velocity(t * 100).norm();
    checksum += estimator.update(Vec3(0, 0, 1), p, Vec3::Zero()).force_N;
  }
  const WristResult w = optimize_wrist(k, q, T.translation(), -T.linear().col(2), Vec3::UnitX());
  checksum += w.objective;
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(std::isfinite(checksum)) << w.objective << " " << plan.at(0.3).transpose();
}

}  // namespace
}  // namespace vfreg::robot
