// The dVRK backend against a fake console on loopback (ctest -R dvrk): the streamer's JSON read
// as cisst writes it, commands written as cisst reads them, and the link's handling of loss,
// staleness, garbage and console states.

#include <gtest/gtest.h>

#include <memory>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "robot/fake_dvrk_console.hpp"
#include "support/allocation_counter.hpp"
#include "support/eventually.hpp"
#include "vfreg/robot/hw/dvrk/mtm_arm.hpp"
#include "vfreg/robot/hw/dvrk/psm_arm.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"
#include "vfreg/robot/hw/dvrk/streamer_json.hpp"
#include "vfreg/robot/control/vf_law.hpp"

namespace vfreg::robot::dvrk {
namespace {

using namespace std::chrono_literals;
using testing::FakeStreamer;
using json = nlohmann::json;

// A datagram as the streamer sends it (the dVRK's share/socket-streamer README, one command).
constexpr const char* kMtmJs =
    R"({"measured_js":{"AutomaticTimestamp":false,"Effort":[0,0,0,0,0,0,0],"Name":["outer_yaw",)"
    R"("shoulder_pitch","elbow_pitch","wrist_platform","wrist_pitch","wrist_yaw","wrist_roll"],)"
    R"("Position":[0.1,0.2,0.30000000000000004,0,0,0,-1.5],"Timestamp":19.699094908999999,)"
    R"("Valid":true,"Velocity":[0,0,0,0,0,0,0]}})"
    "\n";
constexpr const char* kMtmCp =
    R"({"measured_cp":{"AutomaticTimestamp":false,"MovingFrame":"MTML","Position":{"Rotation":)"
    R"([[3.6732051033050439e-06,0.99999999996626898,7.3464102068321324e-06],[-2.6984803280782899e-11,)"
    R"(-7.3464102068321324e-06,0.99999999997301525],[0.99999999999325384,-3.6732051035270885e-06,0]],)"
    R"("Translation":[-1.3388794904003909e-06,-0.36449897370403511,-0.12879999999811512]},)"
    R"("ReferenceFrame":"MTML_base","Timestamp":19.699094908999999,"Valid":true}})";

TEST(DvrkStreamerJson, ReadsJointStateAsTheStreamerWritesIt) {
  ArmFeedback fb;
  ASSERT_EQ(parse_datagram(kMtmJs, fb), Parsed::ok);
  EXPECT_EQ(fb.measured_js.count, 7);
  EXPECT_DOUBLE_EQ(fb.measured_js.position[2], 0.30000000000000004);
  EXPECT_DOUBLE_EQ(fb.measured_js.position[6], -1.5);
  EXPECT_DOUBLE_EQ(fb.measured_js_time, 19.699094908999999);
}

TEST(DvrkStreamerJson, ReadsPoseTwistAndOperatingState) {
  ArmFeedback fb;
  ASSERT_EQ(parse_datagram(kMtmCp, fb), Parsed::ok);
  EXPECT_NEAR(fb.measured_cp.translation().y(), -0.36449897370403511, 1e-15);
  EXPECT_NEAR(fb.measured_cp.linear()(0, 1), 0.99999999996626898, 1e-15);  // rows as cisst writes
  EXPECT_NEAR(fb.measured_cp.linear()(2, 0), 0.99999999999325384, 1e-15);
  ASSERT_EQ(parse_datagram(R"({"measured_cv":{"AutomaticTimestamp":false,"Timestamp":3,"Valid":true,)"
                           R"("VelocityAngular":[0,0,1],"VelocityLinear":[0.01,-0.02,0.03]}})",
                           fb),
            Parsed::ok);
  EXPECT_DOUBLE_EQ(fb.measured_cv.linear.y(), -0.02);
  EXPECT_DOUBLE_EQ(fb.measured_cv.angular.z(), 1.0);
  EXPECT_FALSE(fb.state_known);
  ASSERT_EQ(parse_datagram(R"({"operating_state":{"AutomaticTimestamp":true,"IsBusy":false,)"
                           R"("IsHomed":true,"State":"ENABLED","SubState":"","Timestamp":0,"Valid":true}})",
                           fb),
            Parsed::ok);
  EXPECT_EQ(fb.state, OperatingState::enabled);
  EXPECT_TRUE(fb.homed);
  EXPECT_EQ(fb.state_name(), "ENABLED");
}

TEST(DvrkStreamerJson, InvalidPayloadClearsItsTimeAndNullVectorsAreEmpty) {
  ArmFeedback fb;
  ASSERT_EQ(parse_datagram(kMtmJs, fb), Parsed::ok);
  std::string invalid = kMtmJs;
  invalid.replace(invalid.find("\"Valid\":true"), 12, "\"Valid\":false");
  ASSERT_EQ(parse_datagram(invalid, fb), Parsed::ok);
  EXPECT_EQ(fb.measured_js_time, 0.0);  // CRTK: invalid data carries time 0
  ASSERT_EQ(parse_datagram(R"({"measured_js":{"Effort":null,"Name":["gripper"],"Position":[0.5],)"
                           R"("Timestamp":2,"Valid":true,"Velocity":null}})",
                           fb),
            Parsed::ok);
  EXPECT_EQ(fb.measured_js.count, 1);
}

TEST(DvrkStreamerJson, MalformedAndUnknownDatagramsChangeNothing) {
  ArmFeedback fb;
  ASSERT_EQ(parse_datagram(kMtmJs, fb), Parsed::ok);
  const ArmFeedback before = fb;
  for (const char* bad :
       {"", "not json", "[1,2]", "{}", R"({"measured_js":3})",
        R"({"measured_js":{"Position":[1,2],"Timestamp":1})",                         // no Valid
        R"({"measured_js":{"Position":[1,"a"],"Timestamp":1,"Valid":true}})",         // a string
        R"({"measured_js":{"Position":[1,2],"Velocity":[1],"Timestamp":1,"Valid":true}})",  // sizes
        R"({"measured_js":{"Position":[1,2,3,4,5,6,7,8],"Timestamp":1,"Valid":true}})",     // 8 joints
        R"({"measured_cp":{"Position":{"Rotation":[[1,0],[0,1]],"Translation":[0,0,0]},"Timestamp":1,"Valid":true}})",
        R"({"measured_cp":{"Position":{"Rotation":[[2,0,0],[0,1,0],[0,0,1]],"Translation":[0,0,0]},"Timestamp":1,"Valid":true}})",
        R"({"operating_state":{"State":"DANCING","IsHomed":true}})",
        R"({"measured_js":{"Position":[1e999],"Timestamp":1,"Valid":true}})",
        // a good command beside a bad one: all or nothing
        R"({"measured_cv":{"Timestamp":5,"Valid":true,"VelocityLinear":[1,1,1]},"measured_js":{"Position":"x","Timestamp":1,"Valid":true}})"}) {
    EXPECT_EQ(parse_datagram(bad, fb), Parsed::malformed) << bad;
  }
  EXPECT_EQ(parse_datagram(R"({"jaw/measured_js":{"Position":[0.1]}})", fb), Parsed::unknown);
  EXPECT_EQ(fb.measured_js.position, before.measured_js.position);
  EXPECT_EQ(fb.measured_js_time, before.measured_js_time);
  EXPECT_EQ(fb.measured_cv_time, 0.0);
}

TEST(DvrkStreamerJson, ServoJpAsCisstReadsIt) {
  JointVector goal = JointVector::Zero(), vel = JointVector::Zero();
  goal.head<6>() << 0.1, -0.2, 0.123456789, 1.0, -1.0, 0.5;
  vel.head<6>() << 0.01, 0, 0, 0, 0, -0.02;
  const std::string d = encode_servo_jp(goal, vel, 6);
  ASSERT_FALSE(d.empty());
  EXPECT_LE(d.size(), kMaxCommandBytes);
  const json j = json::parse(d);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(FakeStreamer::validate(FakeStreamer::Arm::psm, "servo_jp", j["servo_jp"]), "");
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(j["servo_jp"]["Goal"][i].get<double>(), goal[i], 1e-9);
    EXPECT_NEAR(j["servo_jp"]["Velocity"][i].get<double>(), vel[i], 1e-9);
  }
  goal[3] = std::nan("");
  EXPECT_TRUE(encode_servo_jp(goal, vel, 6).empty());
  EXPECT_TRUE(encode_servo_jp(goal, vel, 0).empty());
  // The fake rejects what cisst would: no Goal, a wrong size.
  EXPECT_NE(FakeStreamer::validate(FakeStreamer::Arm::psm, "servo_jp", json::parse(R"({"Velocity":[0,0,0,0,0,0]})")), "");
  EXPECT_NE(FakeStreamer::validate(FakeStreamer::Arm::psm, "servo_jp", json::parse(R"({"Goal":[0,0,0]})")), "");
}

TEST(DvrkStreamerJson, ServoCiCarriesAlgorithmOneAndFitsOneDatagram) {
  ImpedanceSpec s;
  s.enabled = true;
  s.R_c = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  s.p_c = Vec3(0.0123, -0.3645, -0.1288);
  s.k_pos = Vec3(-1, -2, -3) * 123.456789;
  s.k_neg = Vec3(-4, -5, -6) * 123.456789;
  s.b_pos = Vec3(-1.5, -2.5, -3.5);
  s.b_neg = Vec3(-4.5, -5.5, -6.5);
  s.a_pos = Vec3(0.1, 0.2, -0.3);
  s.a_neg = Vec3(-0.4, 0.5, 0.6);
  const std::string d = encode_servo_ci(s);
  ASSERT_FALSE(d.empty());
  const json p = json::parse(d)["servo_ci"];
  EXPECT_EQ(FakeStreamer::validate(FakeStreamer::Arm::mtm, "servo_ci", p), "");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p["ForceOrientation"][r][c].get<double>(), s.R_c(r, c), 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p["ForcePosition"][i].get<double>(), s.p_c[i], 1e-12);
    EXPECT_NEAR(p["PositionPositive"]["P"][i].get<double>(), s.k_pos[i], 1e-6);
    EXPECT_NEAR(p["PositionNegative"]["P"][i].get<double>(), s.k_neg[i], 1e-6);
    EXPECT_NEAR(p["PositionPositive"]["D"][i].get<double>(), s.b_pos[i], 1e-9);
    EXPECT_NEAR(p["PositionNegative"]["D"][i].get<double>(), s.b_neg[i], 1e-9);
    EXPECT_NEAR(p["PositionPositive"]["Bias"][i].get<double>(), s.a_pos[i], 1e-9);
    EXPECT_NEAR(p["PositionNegative"]["Bias"][i].get<double>(), s.a_neg[i], 1e-9);
  }
  // The longest numbers there are still fit the streamer's char[1024].
  ImpedanceSpec worst = s;
  const double w = -1.23456789e-123;
  worst.R_c.setConstant(w);
  for (Vec3* v : {&worst.p_c, &worst.k_pos, &worst.k_neg, &worst.b_pos, &worst.b_neg, &worst.a_pos, &worst.a_neg})
    v->setConstant(w);
  const std::string longest = encode_servo_ci(worst);
  ASSERT_FALSE(longest.empty());
  EXPECT_LE(longest.size(), kMaxCommandBytes);
  // Disabled: zero gains, zero force.
  const json z = json::parse(encode_servo_ci(ImpedanceSpec{}))["servo_ci"];
  EXPECT_EQ(z["PositionPositive"]["P"], json::parse("[0,0,0]"));
  s.k_pos[1] = INFINITY;
  EXPECT_TRUE(encode_servo_ci(s).empty());
  // Any member missing is a command the console drops.
  json missing = p;
  missing.erase("OrientationNegative");
  EXPECT_NE(FakeStreamer::validate(FakeStreamer::Arm::mtm, "servo_ci", missing), "");
}

// --- the link and the arms against the fake console

StreamerLinkOptions psm_link(int port) {
  StreamerLinkOptions o;
  o.name = "PSM1";
  o.listen = "127.0.0.1:" + std::to_string(port);
  return o;
}

// Polls every 2 ms: several of these conditions are read-and-check cycles of an arm.
template <class Pred>
bool wait_for(Pred&& p, std::chrono::milliseconds limit = 2000ms) {
  return vfreg::testing::eventually(std::forward<Pred>(p), limit, 2ms);
}

TEST(DvrkPsm, StateRoundTripAndGoalsReachTheArm) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); })) << psm.not_ready_reason();
  psm.read(0.0);
  EXPECT_EQ(psm.operating_state(), OperatingState::enabled);
  EXPECT_GT(psm.measured_time(), 0.0);
  EXPECT_NEAR((psm.measured_js().position.head<6>() - console.q()).norm(), 0.0, 1e-12);
  // The pose from the joints equals the console's own measured_cp.
  EXPECT_NEAR((psm.measured_cp().translation() - psm.console_measured_cp().translation()).norm(), 0.0, 1e-9);
  // A goal 2 cm deeper: the fake arm gets there through servo_jp datagrams.
  JointVector goal = JointVector::Zero();
  goal.head<6>() = console.q();
  goal[2] += 0.02;
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < end && std::abs(console.q()[2] - goal[2]) > 1e-6) {
    psm.read(0.0);
    EXPECT_EQ(psm.servo_jp(goal), Status::ok);
    psm.write(0.0);
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_NEAR(console.q()[2], goal[2], 1e-6) << console.last_command().dump();
  EXPECT_GE(console.accepted.load(), 1);
  EXPECT_EQ(console.rejected.load(), 0) << console.last_error();
  const LinkStats st = psm.link().stats();
  EXPECT_GE(st.sent, static_cast<std::uint64_t>(console.accepted.load()));  // each one it ran was sent
  EXPECT_EQ(st.malformed + st.unknown + st.oversized + st.encode_failures, 0u);
  // Six datagrams a period (measured_cp, measured_cv, measured_js, operating_state,
  // setpoint_cp, local/measured_cp) every 2 ms: at most 3000 a second (fewer when loaded).
  ASSERT_TRUE(wait_for([&] { return psm.link().stats().rate_hz > 0.0; }, 2500ms));
  EXPECT_LE(psm.link().stats().rate_hz, 3000.0 * 1.1);
  JointVector bad = goal;
  bad[0] = std::nan("");
  EXPECT_EQ(psm.servo_jp(bad), Status::invalid);
}

TEST(DvrkPsm, ServoCpGoesAsAFrameTheConsoleTakes) {
  Pose goal = Pose::Identity();
  goal.linear() = Eigen::AngleAxisd(0.4, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  goal.translation() = Vec3(0.01, -0.02, -0.15);
  const json p = json::parse(encode_servo_cp(goal))["servo_cp"];
  EXPECT_EQ(FakeStreamer::validate(FakeStreamer::Arm::psm, "servo_cp", p), "");
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(p["Goal"]["Translation"][r].get<double>(), goal.translation()[r], 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p["Goal"]["Rotation"][r][k].get<double>(), goal.linear()(r, k), 1e-9);
  }
  Pose bad = goal;
  bad.translation().x() = std::nan("");
  EXPECT_TRUE(encode_servo_cp(bad).empty());
  // Through the link: the console runs it.
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  ASSERT_TRUE(wait_for([&] {
    psm.read(0.0);
    EXPECT_EQ(psm.servo_cp(goal), Status::ok);
    psm.write(0.0);
    return console.accepted.load() > 3;
  }));
  EXPECT_EQ(console.rejected.load(), 0) << console.last_error();
  EXPECT_NEAR(console.last_command()["Goal"]["Translation"][2].get<double>(), -0.15, 1e-12);
}

TEST(DvrkPsm, WaitsForEnabledAndHomedAndSaysWhy) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  EXPECT_NE(psm.not_ready_reason().find("nothing from the console"), std::string::npos);
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  console.set_state("DISABLED");
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().find("DISABLED") != std::string::npos; }))
      << psm.not_ready_reason();
  psm.read(0.0);
  EXPECT_EQ(psm.operating_state(), OperatingState::disabled);
  JointVector g = JointVector::Zero();
  g.head<6>() = console.q();
  EXPECT_EQ(psm.servo_jp(g), Status::not_ready);
  console.set_state("ENABLED");
  console.homed = false;
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().find("not homed") != std::string::npos; }));
  psm.read(0.0);
  EXPECT_EQ(psm.operating_state(), OperatingState::disabled);  // not ready
  console.homed = true;
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  console.set_state("FAULT");
  ASSERT_TRUE(wait_for([&] { psm.read(0.0); return psm.operating_state() == OperatingState::fault; }));
}

TEST(DvrkPsm, SilenceAndInvalidDataAreStaleNotOld) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  console.silent = true;
  ASSERT_TRUE(wait_for([&] { psm.read(0.0); return psm.measured_time() == 0.0; }));
  EXPECT_TRUE(wait_for([&] { return psm.link().stats().stale_trips >= 1; }));
  EXPECT_NE(psm.not_ready_reason().find("quiet"), std::string::npos);
  console.silent = false;
  ASSERT_TRUE(wait_for([&] { psm.read(0.0); return psm.measured_time() > 0.0; }));
  // The silent periods, from the console's timestamps (counted once its period is measured,
  // after its first 50 steps).
  EXPECT_TRUE(wait_for([&] { return psm.link().stats().lost >= 10u; })) << psm.link().stats().lost;
  EXPECT_NEAR(psm.link().stats().period_s, 0.002, 0.0005);
  console.invalid = true;
  ASSERT_TRUE(wait_for([&] { psm.read(0.0); return psm.measured_time() == 0.0; }));
}

TEST(DvrkPsm, AStreamWithoutItsJointsIsStaleForThePsm) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  console.silent = true;  // the arm's own stream stops; something else keeps the link busy
  const auto end = std::chrono::steady_clock::now() + 300ms;
  bool went_stale = false;
  while (std::chrono::steady_clock::now() < end) {
    console.send_raw(kMtmCp);  // a measured_cp, no measured_js
    std::this_thread::sleep_for(2ms);
    psm.read(0.0);
    went_stale |= psm.measured_time() == 0.0;
  }
  EXPECT_TRUE(went_stale);
  psm.read(0.0);
  EXPECT_EQ(psm.measured_time(), 0.0);
}

TEST(DvrkPsm, GarbageOversizedAndUnknownAreCountedAndDropped) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  console.send_raw("\x01\x02garbage{{{");
  console.send_raw(R"({"measured_js":{"Position":"nope","Timestamp":1,"Valid":true}})");
  console.send_raw(std::string(9000, ' ') + "{}");
  console.send_raw(R"({"jaw/measured_js":{"Position":[0]}})");
  ASSERT_TRUE(wait_for([&] {
    const LinkStats s = psm.link().stats();
    return s.malformed >= 2 && s.oversized >= 1 && s.unknown >= 1;
  }));
  psm.read(0.0);
  EXPECT_GT(psm.measured_time(), 0.0);  // the stream goes on
  EXPECT_NEAR((psm.measured_js().position.head<6>() - console.q()).norm(), 0.0, 1e-3);
}

TEST(DvrkPsm, AnOlderStateIsCountedAsReorderedAndNotUsed) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  // A measured_js stamped long before the stream's (the fake's clock starts at 100 s).
  console.send_raw(R"({"measured_js":{"Effort":null,"Name":null,"Position":[0.9,0.9,0.2,0.9,0.9,0.9],)"
                   R"("Timestamp":1.0,"Valid":true,"Velocity":null}})");
  ASSERT_TRUE(wait_for([&] { return psm.link().stats().reordered >= 1; }));
  for (int i = 0; i < 20; ++i) {
    psm.read(0.0);
    EXPECT_GT(psm.measured_time(), 100.0);
    EXPECT_NEAR(psm.measured_js().position[0], 0.0, 1e-9);  // never the late one
    std::this_thread::sleep_for(1ms);
  }
}

// The link latches onto the first source that makes the arm ready; another on the same port is
// foreign (dropped, counted) and its joints never reach the loops; after relatch() (a clear) a
// console that took over — a restarted one, from a new port — is taken, its stream afresh.
TEST(DvrkPsm, TheLinkLatchesOntoItsConsoleUntilRelatched) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  auto first = std::make_unique<FakeStreamer>(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  ASSERT_TRUE(psm.link().latched());
  FakeStreamer second(FakeStreamer::Arm::psm, port);
  second.set_joints((Vec6() << 0.4, 0.3, 0.15, 0.2, 0.1, 0.0).finished());
  ASSERT_TRUE(wait_for([&] { return psm.link().stats().foreign > 50; }));
  for (int i = 0; i < 20; ++i) {
    psm.read(0.0);
    EXPECT_NEAR(psm.measured_js().position[0], 0.0, 1e-9);  // the first console's joints only
    std::this_thread::sleep_for(1ms);
  }
  first.reset();  // the first console is gone; a clear relatches
  // (Once its last datagrams are read: one still queued would be taken as the ready console.)
  ASSERT_TRUE(wait_for([&] { return psm.link().monitor().received_ns < rt::monotonic_ns() - 100'000'000; }));
  psm.link().relatch();
  ASSERT_TRUE(wait_for([&] {
    psm.read(0.0);
    return psm.measured_time() > 0.0 && std::abs(psm.measured_js().position[0] - 0.4) < 1e-9;
  }));
  EXPECT_TRUE(psm.link().latched());
}

TEST(DvrkPsm, ControlCallsAllocateNothing) {
  const int port = testing::free_udp_port();
  DvrkPsm psm(psm_link(port));
  psm.start();
  FakeStreamer console(FakeStreamer::Arm::psm, port);
  ASSERT_TRUE(wait_for([&] { return psm.not_ready_reason().empty(); }));
  JointVector g = JointVector::Zero();
  g.head<6>() = console.q();
  testing::AllocationScope scope;
  for (int i = 0; i < 500; ++i) {
    psm.read(0.0);
    (void)psm.measured_cp();
    (void)psm.operating_state();
    (void)psm.servo_jp(g);
    psm.write(0.0);
  }
  EXPECT_EQ(scope.count(), 0u);
}

// Renders `s` each cycle until the console ran a few of the commands, and none was refused.
::testing::AssertionResult render_until_accepted(DvrkMtm& mtm, FakeStreamer& console, const ImpedanceSpec& s) {
  const bool ran = wait_for([&] {
    mtm.read(0.0);
    const bool ok = mtm.servo_ci(s) == Status::ok;
    mtm.write(0.0);
    return ok && console.accepted.load() > 5;
  });
  if (!ran) return ::testing::AssertionFailure() << "the console ran " << console.accepted.load();
  if (console.rejected.load() != 0) return ::testing::AssertionFailure() << console.last_error();
  return ::testing::AssertionSuccess();
}

TEST(DvrkMtm, ImpedanceGoesAsServoCiAndWrenchesDoNot) {
  const int port = testing::free_udp_port();
  StreamerLinkOptions o = psm_link(port);
  o.name = "MTMR";
  o.flag = "--dvrk-mtm-listen";
  DvrkMtm mtm(o);
  mtm.start();
  FakeStreamer console(FakeStreamer::Arm::mtm, port);
  ASSERT_TRUE(wait_for([&] { return mtm.not_ready_reason().empty(); })) << mtm.not_ready_reason();
  mtm.read(0.0);
  const Pose T_console = MtmKinematics::mtm_right().forward(console.mtm_q_);
  EXPECT_NEAR((mtm.measured_cp().translation() - T_console.translation()).norm(), 0.0, 1e-12);
  ImpedanceSpec s;
  s.enabled = true;
  s.p_c = Vec3(0.01, -0.36, -0.13);
  s.k_neg = Vec3(0, 0, -300);
  s.b_neg = Vec3(0, 0, -5);
  Wrench push;
  push.force = Vec3(1, 0, 0);
  EXPECT_EQ(mtm.servo_cf(push), Status::not_supported);
  ASSERT_TRUE(render_until_accepted(mtm, console, s));
  const json last = console.last_command();
  EXPECT_DOUBLE_EQ(last["PositionNegative"]["P"][2].get<double>(), -300.0);
  EXPECT_DOUBLE_EQ(last["ForcePosition"][0].get<double>(), 0.01);
  // The zero wrench (the safe state) is zero gains.
  EXPECT_EQ(mtm.servo_cf(Wrench{}), Status::ok);
  ASSERT_TRUE(wait_for([&] {
    mtm.write(0.0);
    return console.last_command()["PositionNegative"]["P"] == json::parse("[0,0,0]");
  }));
}

// servo_jf = J_vᵀ·f: the efforts the console gets are the Jacobian's transpose times the force
// Algorithm 1 gives at the pose of the MTM's DH table (the console's measured_cp agrees with it).
TEST(DvrkMtm, JointEffortModeSendsJacobianTransposeTimesTheFixtureForce) {
  const int port = testing::free_udp_port();
  StreamerLinkOptions o = psm_link(port);
  o.name = "MTMR";
  DvrkMtm mtm(o, MtmEffort::joint);
  mtm.start();
  FakeStreamer console(FakeStreamer::Arm::mtm, port);
  ASSERT_TRUE(wait_for([&] { return mtm.not_ready_reason().empty(); })) << mtm.not_ready_reason();
  mtm.read(0.0);
  const MtmKinematics k = MtmKinematics::mtm_right();
  Pose T;
  const Jacobian3x7 J = k.position_jacobian(console.mtm_q_, &T);
  EXPECT_NEAR((mtm.measured_cp().translation() - T.translation()).norm(), 0.0, 1e-9);
  // A one-sided wall 5 mm above the handle's x: pushing back with -400 N/m · e.
  ImpedanceSpec s;
  s.enabled = true;
  s.p_c = T.translation() + Vec3(-0.005, 0, 0);
  s.k_pos = Vec3(-400, 0, 0);
  const Vec3 f = vf_force(s, T.translation(), Vec3::Zero());
  ASSERT_NEAR(f.x(), -2.0, 1e-9);
  ASSERT_TRUE(render_until_accepted(mtm, console, s));
  const json tau = console.last_command()["ForceTorque"];
  ASSERT_EQ(tau.size(), 7u);
  const Vec7 expected = J.transpose() * f;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(tau[i].get<double>(), expected[i], 1e-6) << "joint " << i + 1;
  // A plain force goes the same way; torques cannot.
  Wrench w;
  w.force = Vec3(0, 0, 1.5);
  EXPECT_EQ(mtm.servo_cf(w), Status::ok);
  w.torque = Vec3(0.1, 0, 0);
  EXPECT_EQ(mtm.servo_cf(w), Status::not_supported);
  // Allocation-free on the control side.
  testing::AllocationScope scope;
  for (int i = 0; i < 200; ++i) {
    mtm.read(0.0);
    (void)mtm.servo_ci(s);
    mtm.write(0.0);
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(DvrkLink, ListenAddressErrorsNameTheFlag) {
  StreamerLinkOptions o;
  o.listen = "127.0.0.1:notaport";
  try {
    DvrkPsm p(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--dvrk-psm-listen"), std::string::npos) << e.what();
  }
  const int port = testing::free_udp_port();
  DvrkPsm first(psm_link(port));
  EXPECT_THROW(DvrkPsm second(psm_link(port)), std::runtime_error);  // the port is taken
}

}  // namespace
}  // namespace vfreg::robot::dvrk
