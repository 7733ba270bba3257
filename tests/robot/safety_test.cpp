// The supervisor (robot/safety): the force limit where the sensed force enters, the NaN guard on
// every command, the cap on the force rendered to the hand, the behaviours a rig without a force
// sensor may not run, and the safe stop on the simulated devices.

#include <gtest/gtest.h>

#include <limits>

#include "support/allocation_counter.hpp"
#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/safety/safe_stop.hpp"
#include "vfreg/robot/safety/supervisor.hpp"
#include "vfreg/robot/sim/mtm_sim.hpp"
#include "vfreg/robot/sim/psm_sim.hpp"
#include "vfreg/robot/sim/stage_sim.hpp"

namespace vfreg::robot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Supervisor, ForceAboveTheLimitTripsForceLimitAtOnce) {
  rt::FaultLatch latch;
  Supervisor s({}, latch);  // 3 N
  EXPECT_TRUE(s.check_force(Vec3(0.0, 2.0, -2.2), 1));  // 2.97 N: under
  EXPECT_FALSE(latch.tripped());
  EXPECT_FALSE(s.check_force(Vec3(0.0, 0.0, -6.0), 2));  // the 6 N contact
  ASSERT_TRUE(latch.tripped());
  EXPECT_EQ(latch.reason(), rt::FaultReason::force_limit);
  EXPECT_EQ(latch.time_ns(), 2);
}

TEST(Supervisor, ANonFiniteForceIsAFaultOfItsOwn) {
  rt::FaultLatch latch;
  Supervisor s({}, latch);
  EXPECT_FALSE(s.check_force(Vec3(0.1, kNaN, 0.0), 5));
  EXPECT_EQ(latch.reason(), rt::FaultReason::non_finite);
}

// A spec whose wall presses the hand with 20 N along +x at the origin.
ImpedanceSpec stiff_wall() {
  ImpedanceSpec w;
  w.enabled = true;
  w.p_c = Vec3(0.01, 0, 0);
  w.k_neg = Vec3(2000, 0, 0);  // e_x = -0.01 m: 2000 · -0.01 = -20 N
  return w;
}

TEST(Supervisor, TheHandFeelsAtMostTheMasterForceLimit) {
  rt::FaultLatch latch;
  SafetyOptions o;
  o.master_force_limit_N = 4.0;
  Supervisor s(o, latch);
  MasterCommand m;
  m.spec = stiff_wall();
  ASSERT_NEAR(vf_force(m.spec, Vec3::Zero(), Vec3::Zero()).norm(), 20.0, 1e-9);
  MasterState ms;
  SlaveCommand sc;
  SlaveState ss;
  s.gate(m, ms, sc, ss, 1);
  EXPECT_FALSE(latch.tripped());
  ASSERT_TRUE(m.spec.enabled);
  // At the master's state now the scaled gains give the limit, with the direction kept.
  const Vec3 f = vf_force(m.spec, Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(f.norm(), 4.0, 1e-9);
  EXPECT_NEAR(f.x(), -4.0, 1e-9);
  // Deeper into the wall the device's own cap (max_force_N) holds it at the limit too.
  EXPECT_NEAR(vf_force(m.spec, Vec3(-0.05, 0, 0), Vec3::Zero()).norm(), 4.0, 1e-9);
  // A spec under the limit is left as it was.
  MasterCommand soft;
  soft.spec = stiff_wall();
  soft.spec.k_neg *= 0.1;  // 2 N
  s.gate(soft, ms, sc, ss, 1);
  EXPECT_NEAR(vf_force(soft.spec, Vec3::Zero(), Vec3::Zero()).norm(), 2.0, 1e-9);
}

// One cycle's commands and states, the master's spec the stiff wall.
struct Cycle {
  MasterCommand m;
  MasterState ms;
  SlaveCommand sc;
  SlaveState ss;
  Cycle() { m.spec = stiff_wall(); }
};

TEST(Supervisor, ANaNInAnyCommandTripsNonFiniteAndHoldsAtTheMeasuredPosition) {
  for (int which = 0; which < 5; ++which) {
    rt::FaultLatch latch;
    Supervisor s({}, latch);
    Cycle cy;
    auto& [m, ms, sc, ss] = cy;
    sc.x_des = Vec3(0.01, 0.02, 0.03);
    ss.p = Vec3(0.001, 0.002, 0.003);
    if (which == 0) m.spec.b_pos.y() = kNaN;
    if (which == 1) sc.x_des.z() = std::numeric_limits<double>::infinity();
    if (which == 2) sc.force_N = kNaN;
    if (which == 3) sc.n.x() = kNaN;
    if (which == 4) m.spec.R_c(1, 1) = kNaN;
    s.gate(m, ms, sc, ss, 7);
    EXPECT_EQ(latch.reason(), rt::FaultReason::non_finite) << which;
    EXPECT_FALSE(m.spec.enabled) << which;  // zero force on the hand
    EXPECT_EQ(sc.x_des, ss.p) << which;     // the slave holds where it is
    EXPECT_DOUBLE_EQ(sc.force_N, 0.0);
    EXPECT_EQ(sc.n, Vec3::Zero());
  }
}

TEST(Supervisor, ARigWithoutAForceSensorRunsNoForceLoop) {
  rt::FaultLatch latch;
  SafetyOptions o;
  o.has_force_sensor = false;
  const Supervisor s(o, latch);
  for (Behavior b : {Behavior::hold, Behavior::follow, Behavior::safe}) EXPECT_TRUE(s.allows(b));
  for (Behavior b : {Behavior::vf, Behavior::scan}) {
    EXPECT_FALSE(s.allows(b));
    EXPECT_NE(std::string(s.refusal(b)).find("force sensor"), std::string::npos);
  }
  const Supervisor with({}, latch);
  EXPECT_TRUE(with.allows(Behavior::vf));
}

TEST(Supervisor, CycleMethodsAllocateNothing) {
  rt::FaultLatch latch;
  Supervisor s({}, latch);
  Cycle cy;
  auto& [m, ms, sc, ss] = cy;
  const testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    s.check_force(Vec3(0, 0, 0.5), i);
    s.gate(m, ms, sc, ss, i);
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(SafeStop, SimulatedDevicesHoldAtOnceAndStayThere) {
  SimMtm mtm;
  SimPsm psm;
  JointVector goal = JointVector::Zero();
  goal.head<6>() = psm.q() + Vec6::Constant(0.05);
  ASSERT_EQ(psm.servo_jp(goal), Status::ok);
  for (int i = 0; i < 20; ++i) psm.step();  // moving toward the goal
  ASSERT_EQ(mtm.servo_ci(stiff_wall()), Status::ok);
  const SafeStopReport r = safe_stop(StopReason::signal, mtm, psm);
  EXPECT_TRUE(r.confirmed);
  EXPECT_EQ(r.reason, StopReason::signal);
  EXPECT_LT(r.seconds_to_safe, 0.5);
  const Vec6 q = psm.q();
  for (int i = 0; i < 500; ++i) psm.step();
  EXPECT_LT((psm.q() - q).norm(), 1e-3);  // braked where it was, not on to the old goal
  mtm.step(Vec3::Zero());
  EXPECT_EQ(mtm.rendered_force(), Vec3::Zero());  // zero gains
  ASSERT_TRUE(mtm.holding());
  ASSERT_EQ(mtm.servo_ci(stiff_wall()), Status::ok);  // a command afterwards ends the hold
  EXPECT_FALSE(mtm.holding());
}

TEST(SafeStop, TheStageBrakesToZeroVelocity) {
  SimMtm mtm;
  SimStage stage;
  ASSERT_EQ(stage.servo_cv(linear_twist(Vec3(0.01, 0, 0))), Status::ok);
  for (int i = 0; i < 200; ++i) stage.step();
  ASSERT_GT(stage.velocity().norm(), 1e-3);
  EXPECT_TRUE(safe_stop(StopReason::end, mtm, stage).confirmed);
  for (int i = 0; i < 500; ++i) stage.step();
  EXPECT_LT(stage.velocity().norm(), 1e-6);
}

TEST(SafeStop, NamesEveryReason) {
  EXPECT_STREQ(to_string(StopReason::end), "end");
  EXPECT_STREQ(to_string(StopReason::signal), "signal");
  EXPECT_STREQ(to_string(StopReason::fault), "fault");
  EXPECT_STREQ(to_string(StopReason::exception), "exception");
  EXPECT_STREQ(rt::to_string(rt::FaultReason::non_finite), "non_finite");
  EXPECT_STREQ(rt::to_string(rt::FaultReason::exception), "exception");
}

}  // namespace
}  // namespace vfreg::robot
