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

}  // namespace
}  // namespace vfreg::robot
