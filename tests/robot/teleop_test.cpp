// TeleOp: a fixture swap under the tool moves the VF origin over a ramp that bounds the force
// rate (≤ 0.5 N per 10 ms); behaviours: the safe state on a fault, and hold after it is cleared.

#include <gtest/gtest.h>

#include "flat_fixture.hpp"
#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/teleop/teleop.hpp"

namespace vfreg::robot {
namespace {

// The largest change of the rendered master force over any 10 ms (5 TeleOp cycles).
double max_force_step(double new_z_mm, const TeleOpOptions& o) {
  TeleOp teleop(o);
  auto a = testing::flat_fixture(1, 0.0), b = testing::flat_fixture(2, new_z_mm);
  TeleOpInput in;
  in.slave.p = Vec3(0.001, 0.0005, 0.0025);  // the probe in the tissue: a force on the hand
  in.master.p = Vec3::Zero();
  in.fixture = a.get();
  teleop.request(Behavior::vf);
  std::vector<double> f;
  for (int i = 0; i < 400; ++i) {
    in.t = i * 0.002;
    if (i == 200) in.fixture = b.get();
    const TeleOpOutput out = teleop.update(in);
    f.push_back(vf_force(out.master.spec, in.master.p, Vec3::Zero()).norm());
  }
  double worst = 0.0;
  for (std::size_t i = 120; i + 5 < f.size(); ++i) worst = std::max(worst, std::abs(f[i + 5] - f[i]));
  return worst;
}

TEST(TeleOp, FixtureSwapRampsTheForceAtMostHalfANewtonPer10ms) {
  TeleOpOptions o;
  const double ramped = max_force_step(1.0, o);  // the new surface 1 mm higher under the tool
  TeleOpOptions abrupt = o;
  abrupt.swap_force_rate_N_s = 1e9;
  abrupt.min_swap_ramp_s = 0.0;
  const double step = max_force_step(1.0, abrupt);
  std::printf("force change per 10 ms at the swap: %.3f N ramped, %.3f N without the ramp\n",
              ramped, step);
  EXPECT_GT(step, 2.0);  // the swap really moves the wall under the hand
  EXPECT_LE(ramped, 0.5);
}

TEST(TeleOp, FaultGivesTheSafeStateAndClearingGivesHold) {
  TeleOp teleop;
  auto a = testing::flat_fixture(1, 0.0);
  TeleOpInput in;
  in.fixture = a.get();
  in.slave.p = Vec3(0, 0, 0.0028);
  in.slave.contact.in_contact = true;
  in.slave.contact.normal = Vec3::UnitZ();
  teleop.request(Behavior::vf);
  TeleOpOutput out = teleop.update(in);
  EXPECT_EQ(out.behavior, Behavior::vf);
  in.fault = true;
  in.t = 0.002;
  out = teleop.update(in);
  EXPECT_EQ(out.behavior, Behavior::safe);
  EXPECT_FALSE(out.master.spec.enabled);                     // zero force on the hand
  EXPECT_NEAR(out.slave.x_des.z(), 0.0028 + 0.002, 1e-12);   // backs off along the normal
  EXPECT_DOUBLE_EQ(out.slave.force_N, 0.0);
  in.fault = false;
  in.t = 0.004;
  out = teleop.update(in);
  EXPECT_EQ(out.behavior, Behavior::hold);  // not back to VF by itself
}

// The master-slave registration (the dVRK console's): with the master base turned 90° about z
// from the task frame, +x of the hand moves the slave along R·x = +y, and the velocity goes the
// same way.
TEST(TeleOp, RegistrationTurnsTheHandsMotionIntoTheTaskFrame) {
  TeleOpOptions o;
  o.R_task_master = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  TeleOp teleop(o);
  TeleOpInput in;
  in.slave.p = Vec3(0.01, 0.02, 0.03);
  teleop.request(Behavior::follow);
  (void)teleop.update(in);  // anchors here
  in.t = 0.002;
  in.master.p = Vec3(0.010, 0, 0);  // 10 mm along the master's +x
  in.master.v = Vec3(0.1, 0, 0);
  const TeleOpOutput out = teleop.update(in);
  const Vec3 moved = out.slave.x_des - Vec3(0.01, 0.02, 0.03);
  EXPECT_NEAR(moved.x(), 0.0, 1e-12);
  EXPECT_NEAR(moved.y(), o.scale * 0.010, 1e-12);  // along R·x
  EXPECT_NEAR(moved.z(), 0.0, 1e-12);
  EXPECT_NEAR(out.slave.x_dot_ff.y(), o.scale * 0.1, 1e-12);
  EXPECT_NEAR(out.slave.x_dot_ff.x(), 0.0, 1e-12);
}

// The rendered VF turns with it: the same fixture under the same probe, rendered through a
// registration R, pushes the hand with Rᵀ·(the force it renders without one), at the master
// position that maps to the same slave position; here R takes the master's +y onto the task's
// +z, so the flat surface's push (task +z) reaches the hand along the master's +y.
TEST(TeleOp, RegistrationTurnsTheRenderedFixtureBackToTheMaster) {
  auto render = [](const Mat3& R) {
    TeleOpOptions o;
    o.R_task_master = R;
    o.switch_ramp_s = 0.0;
    TeleOp teleop(o);
    auto f = testing::flat_fixture(1, 0.0);
    TeleOpInput in;
    in.fixture = f.get();
    in.slave.p = Vec3(0.001, 0.0005, 0.0025);  // the probe inside the surface's reach
    teleop.request(Behavior::vf);
    const TeleOpOutput out = teleop.update(in);
    EXPECT_TRUE(out.master.spec.enabled);
    // 0.5 mm into the tissue from where the master was anchored, in the master's frame.
    const Vec3 into_master = R.transpose() * Vec3(0, 0, -0.0005) / o.scale;
    return vf_force(out.master.spec, in.master.p + into_master, Vec3::Zero()).eval();
  };
  const Mat3 R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // y -> z
  const Vec3 plain = render(Mat3::Identity()), turned = render(R);
  ASSERT_GT(plain.norm(), 0.1);
  EXPECT_GT(plain.z(), 0.9 * plain.norm());  // out of the tissue
  EXPECT_NEAR((R * turned - plain).norm(), 0.0, 1e-9) << turned.transpose();
  EXPECT_GT(turned.y(), 0.9 * turned.norm());  // the master's +y
}

// No operator at the handle: the slave stays where it was and the hand feels nothing; when the
// operator is back the motion resumes from there (re-anchored, no jump).
TEST(TeleOp, AnAbsentOperatorHoldsTheSlaveAndReanchorsOnReturn) {
  TeleOp teleop;
  auto f = testing::flat_fixture(1, 0.0);
  TeleOpInput in;
  in.fixture = f.get();
  in.slave.p = Vec3(0.001, 0.0005, 0.0025);
  teleop.request(Behavior::vf);
  for (int i = 0; i < 100; ++i) {  // engaged: the force target ramps up along the normal
    in.t = i * 0.002;
    ASSERT_GT(teleop.update(in).slave.n.norm(), 0.5);
  }
  ASSERT_GT(teleop.update(in).slave.force_N, 0.5);
  in.master.operator_present = false;
  in.master.p = Vec3(0.02, 0, 0);  // the handle drifts while nobody holds it
  in.t = 0.202;
  TeleOpOutput out = teleop.update(in);
  EXPECT_EQ(out.slave.x_des, in.slave.p);
  EXPECT_FALSE(out.master.spec.enabled);
  EXPECT_EQ(out.slave.n, Vec3::Zero());  // no force control: nothing pressed into the tissue
  EXPECT_DOUBLE_EQ(out.slave.force_N, 0.0);
  in.master.operator_present = true;
  in.t = 0.204;
  out = teleop.update(in);
  EXPECT_NEAR((out.slave.x_des - in.slave.p).norm(), 0.0, 1e-12);  // from here, not a 4 mm jump
  in.master.p = Vec3(0.03, 0, 0);
  in.t = 0.206;
  out = teleop.update(in);
  EXPECT_NEAR(out.slave.x_des.x() - in.slave.p.x(), 0.2 * 0.01, 1e-12);
}

}  // namespace
}  // namespace vfreg::robot
