// vfreg-robot --backend dvrk as a whole (ctest -R dvrk): the real process against a fake console
// (a kinematic PSM and an MTM behind the streamer's format) and a fake Net F/T on loopback — a
// clean hold, a stream that goes silent mid-run (FAULT, exit 6, the reason in the stats), arms
// that are not ready, and flags that do not fit together.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "robot/fake_dvrk_console.hpp"
#include "robot/fake_net_ft.hpp"
#include "support/command.hpp"
#include "support/files.hpp"
#include "support/cycle_stats.hpp"
#include "support/child_process.hpp"

namespace vfreg::robot {
namespace {

namespace fs = std::filesystem;
using vfreg::testing::read_json;
using vfreg::testing::temp_dir;
using namespace std::chrono_literals;
using testing::FakeStreamer;

struct Console {
  explicit Console(double period_s = 0.002) : period(period_s) {}
  double period;
  int psm_port = testing::free_udp_port(), mtm_port = testing::free_udp_port();
  FakeStreamer psm{FakeStreamer::Arm::psm, psm_port, period}, mtm{FakeStreamer::Arm::mtm, mtm_port, period};
  testing::FakeNetFt ft{ati::Calibration{}};
  std::string arms() const {  // the console's arms alone: no force sensor
    return std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:") + std::to_string(psm_port) +
           " --dvrk-mtm-listen 127.0.0.1:" + std::to_string(mtm_port);
  }
  std::string flags() const {
    return arms() + " --ati 127.0.0.1:" + std::to_string(ft.port()) +
           " --ati-counts-per-force 1000000 --ati-counts-per-torque 1000000";
  }
};

// The tool tip the fake PSM's joints put, m.
Vec3 tip(FakeStreamer& psm) {
  return psm.measured_cp().translation();
}

const nlohmann::json* device(const nlohmann::json& stats, const std::string& name) {
  for (const auto& d : stats["devices"])
    if (d["name"] == name) return &d;
  return nullptr;
}

TEST(DvrkHold, CleanRunAgainstAFakeConsoleAndNetFt) {
  Console c;
  Wrench w;
  w.force = Vec3(0.2, -0.1, 0.5);
  w.torque = Vec3(0.01, 0.0, -0.02);
  c.ft.set_wrench(w);
  const robot::Vec6 q0 = c.psm.q();
  const fs::path d = temp_dir("dvrk", "hold");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) + " --scenario hold --duration-s 2 --no-realtime --stats " +
          (d / "stats.json").string() + " --report " + (d / "report.json").string() + " --record " +
          (d / "record.csv").string(),
      &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json s = read_json(d / "stats.json"), r = read_json(d / "report.json");
  EXPECT_EQ(s["fault"]["reason"], "none");
  EXPECT_EQ(s["watchdog_trips"].get<int>(), 0);
  // The loops turn the tool-mounted sensor's force into the task frame, whose z points back up
  // the shaft: the sensor's +z (along the tool) is the task's -z; the magnitude stays.
  std::ifstream rec(d / "record.csv");
  std::string line, last;
  while (std::getline(rec, line)) last = line;
  std::vector<double> cols;
  std::stringstream ls(last);
  for (std::string v; std::getline(ls, v, ',');) cols.push_back(std::atof(v.c_str()));
  ASSERT_GE(cols.size(), 3u);
  const Vec3 f_task(cols[cols.size() - 3], cols[cols.size() - 2], cols[cols.size() - 1]);
  EXPECT_NEAR(f_task.z(), -w.force.z(), 1e-4);
  EXPECT_NEAR(f_task.norm(), w.force.norm(), 1e-4);
  testing::expect_no_allocation_or_lock_in_cycles(s);
  // The force as the sensor gives it (no bias, no tool transform): the fake's wrench.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r["hold"]["force_mean_N"][i].get<double>(), w.force[i], 1e-5);
    EXPECT_LT(r["hold"]["force_sd_N"][i].get<double>(), 1e-5);
  }
  // The slave held where it was: the MLC kept sending the held goal, the arm did not move.
  EXPECT_LT(r["hold"]["slave_drift_mm"].get<double>(), 0.05);
  EXPECT_LT((c.psm.q() - q0).norm(), 1e-4);
  // One command per MLC cycle that ran (500 a second; a loaded machine skips some of the 2 s),
  // less what UDP on loopback drops.
  const double slave_cycles = testing::loop_cycles(s, "slave_mlc"),
               master_cycles = testing::loop_cycles(s, "master_mlc");
  EXPECT_GT(slave_cycles, 100.0);
  EXPECT_GT(c.psm.accepted.load(), 0.5 * slave_cycles) << slave_cycles << " slave MLC cycles";
  EXPECT_EQ(c.psm.rejected.load(), 0) << c.psm.last_error();
  // The master rendered zero force: servo_ci with zero gains.
  EXPECT_GT(c.mtm.accepted.load(), 0.5 * master_cycles) << master_cycles << " master MLC cycles";
  EXPECT_EQ(c.mtm.rejected.load(), 0) << c.mtm.last_error();
  EXPECT_EQ(c.mtm.last_command("servo_ci")["PositionPositive"]["P"], nlohmann::json::parse("[0,0,0]"));
  // The end of the scenario is a safe stop: zero gains, then the console's hold, on both arms.
  EXPECT_EQ(c.mtm.last_command_name(), "hold");
  EXPECT_EQ(c.psm.last_command_name(), "hold");
  EXPECT_EQ(s["safe_stop"]["reason"], "end");
  EXPECT_TRUE(s["safe_stop"]["confirmed"].get<bool>()) << s["safe_stop"].dump();
  // One entry per device.
  for (const char* name : {"PSM1", "MTMR", "net_ft"}) {
    const nlohmann::json* e = device(s, name);
    ASSERT_TRUE(e) << name << " " << s["devices"].dump();
    for (const char* k : {"received", "malformed", "lost", "reordered", "stale_trips", "rate_hz"})
      EXPECT_TRUE(e->contains(k)) << name << " " << k;
    EXPECT_GT((*e)["received"].get<long>(), 1000) << name;
    EXPECT_EQ((*e)["malformed"].get<long>(), 0) << name;
    EXPECT_EQ((*e)["stale_trips"].get<long>(), 0) << name << " (a VM stall of 0.4 s?)";
    EXPECT_GT((*e)["rate_hz"].get<double>(), 0.0) << name;
  }
}

// vfreg-robot on a thread of its own, for a test that acts on the console while it runs: the
// constructor returns once the PSM has taken 100 commands (the loops drive it).
struct BackgroundRobot {
  std::string out;
  int code = 0;
  std::thread thread;
  BackgroundRobot(const std::string& args, FakeStreamer& psm)
      : thread([this, args] { out = testing::run_command(std::string(VFREG_ROBOT) + args, &code); }) {
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (psm.accepted.load() < 100 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(5ms);
  }
  void join() { thread.join(); }
  ~BackgroundRobot() {
    if (thread.joinable()) thread.join();
  }
};

// Mid-run, once the PSM is being commanded, something goes wrong at the console.
struct MidRunFault {
  const char* name;
  void (*inflict)(FakeStreamer& psm);
  const char* fault;  // what the stats must say
};

class DvrkHoldFault : public ::testing::TestWithParam<MidRunFault> {};

TEST_P(DvrkHoldFault, EndsInFaultWithExitSixAndTheReason) {
  Console c;
  const fs::path d = temp_dir("dvrk", GetParam().name);
  // Tolerant of a VM stall (stale 0.4 s): the MTM, which nothing happens to, must not trip.
  BackgroundRobot robot(c.flags() + testing::tolerant_config(d) +
                                   " --scenario hold --duration-s 3 --no-realtime --stats " +
                                   (d / "stats.json").string() + " --report " + (d / "report.json").string(), c.psm);
  GetParam().inflict(c.psm);
  robot.join();
  ASSERT_EQ(robot.code, 6) << robot.out;
  EXPECT_NE(robot.out.find("FAULT"), std::string::npos) << robot.out;
  const nlohmann::json s = read_json(d / "stats.json"), r = read_json(d / "report.json");
  EXPECT_EQ(s["fault"]["reason"], GetParam().fault);
  EXPECT_EQ(r["fault"], GetParam().fault);
  EXPECT_EQ((*device(s, "MTMR"))["stale_trips"].get<long>(), 0);
  if (std::string(GetParam().name) == "silent") {
    EXPECT_GE((*device(s, "PSM1"))["stale_trips"].get<long>(), 1);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Console, DvrkHoldFault,
    ::testing::Values(MidRunFault{"silent", [](FakeStreamer& p) { p.silent = true; }, "stale_slave"},
                      MidRunFault{"invalid", [](FakeStreamer& p) { p.invalid = true; }, "stale_slave"},
                      MidRunFault{"disabled", [](FakeStreamer& p) { p.set_state("DISABLED"); }, "device_fault"}),
    [](const auto& i) { return std::string(i.param.name); });

TEST(DvrkHold, JointEffortMasterRendersZeroAsServoJf) {
  Console c;
  const fs::path d = temp_dir("dvrk", "jf");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) +
          " --dvrk-mtm-effort jf --scenario hold --duration-s 1 --no-realtime --stats " + (d / "stats.json").string(),
      &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_GT(c.mtm.accepted.load(), 100);
  EXPECT_EQ(c.mtm.rejected.load(), 0) << c.mtm.last_error();
  const nlohmann::json tau = c.mtm.last_command("servo_jf")["ForceTorque"];
  EXPECT_EQ(c.mtm.last_command_name(), "hold");
  ASSERT_EQ(tau.size(), 7u);
  for (const auto& t : tau) EXPECT_EQ(t.get<double>(), 0.0);  // hold: no force on the hand
  testing::expect_no_allocation_or_lock_in_cycles(read_json(d / "stats.json"));
}

TEST(DvrkHold, WaitsForTheArmsAndSaysWhichAndWhy) {
  Console c;
  c.psm.set_state("DISABLED");
  int code = 0;
  std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + " --scenario hold --duration-s 1 --ready-timeout 1 --no-realtime", &code);
  EXPECT_EQ(code, 4) << out;
  EXPECT_NE(out.find("PSM1"), std::string::npos) << out;
  EXPECT_NE(out.find("DISABLED"), std::string::npos) << out;
  c.psm.set_state("ENABLED");
  c.mtm.homed = false;
  out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + " --scenario hold --duration-s 1 --ready-timeout 1 --no-realtime", &code);
  EXPECT_EQ(code, 4) << out;
  EXPECT_NE(out.find("MTMR"), std::string::npos) << out;
  EXPECT_NE(out.find("not homed"), std::string::npos) << out;
}

TEST(DvrkHold, FlagsThatDoNotFitAreConfigErrors) {
  const std::string robot = VFREG_ROBOT;
  for (const std::string& args :
       {std::string(" --backend dvrk --scenario hold"),                                  // no PSM address
        std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --ati 127.0.0.1"),    // no counts
        std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --ati 127.0.0.1 --ati-counts-per-force 1"
                    " --ati-counts-per-torque 1 --ati-calibration x.xml"),               // both
        std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --scenario explore"), // no sensor
        std::string(" --backend dvrk --dvrk-psm-listen nowhere --scenario hold"),        // no port
        std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --dvrk-mtm-effort torque"),
        std::string(" --ati 127.0.0.1 --ati-counts-per-force 1 --ati-counts-per-torque 1"),  // sim
        std::string(" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --ati 127.0.0.1 "
                    "--ati-calibration /nonexistent/netftapi2.xml --scenario hold")}) {
    int code = 0;
    const std::string out = testing::run_command(robot + args + " --no-realtime --ready-timeout 1", &code);
    EXPECT_EQ(code, 2) << args << "\n" << out;
    EXPECT_NE(out.find("vfreg-robot: "), std::string::npos) << out;
  }
}

// Issue 31's closed loops: the supervisor's force limit and safe stop against the fake console.
TEST(DvrkSafety, ASixNewtonContactEndsInForceLimitAndTheArmsHold) {
  Console c;
  const fs::path d = temp_dir("dvrk", "force_limit");
  BackgroundRobot robot(c.flags() + testing::tolerant_config(d) +
                                   " --scenario hold --duration-s 20 --no-realtime --stats " +
                                   (d / "stats.json").string(), c.psm);
  Wrench w;
  w.force = Vec3(0.0, 0.0, 6.0);  // a 6 N contact
  c.ft.set_wrench(w);
  const auto pressed = std::chrono::steady_clock::now();
  robot.join();
  const double to_exit = std::chrono::duration<double>(std::chrono::steady_clock::now() - pressed).count();
  ASSERT_EQ(robot.code, 6) << robot.out;
  const nlohmann::json s = read_json(d / "stats.json");
  EXPECT_EQ(s["fault"]["reason"], "force_limit");
  EXPECT_GT(s["fault"]["at_s"].get<double>(), 0.0);
  EXPECT_EQ(s["safe_stop"]["reason"], "fault");
  EXPECT_TRUE(s["safe_stop"]["confirmed"].get<bool>()) << s["safe_stop"].dump();
  EXPECT_LT(to_exit, 10.0) << "the run ends at the fault, not at its 20 s";
  // The slave's last commands: a goal at its measured joints, then the console's hold.
  const std::vector<std::string> psm = c.psm.recent_commands(), mtm = c.mtm.recent_commands();
  ASSERT_FALSE(psm.empty());
  EXPECT_EQ(psm.back(), "hold");
  EXPECT_EQ(c.mtm.last_command_name(), "hold");
  EXPECT_EQ(c.mtm.last_command("servo_ci")["PositionPositive"]["P"], nlohmann::json::parse("[0,0,0]"));
}

TEST(DvrkSafety, SigtermInTheMiddleOfVfLeavesTheConsoleHoldingWithZeroMasterGains) {
  Console c;
  const fs::path d = temp_dir("dvrk", "sigterm");
  testing::ChildProcess robot(std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) +
                                  " --scenario hold --console --no-realtime --stats " +
                                  (d / "stats.json").string(),
                              d / "out.log");
  ASSERT_TRUE(robot.wait_for_output("vfreg-robot console:", 20.0)) << robot.output();
  robot.write_line("vf");
  ASSERT_TRUE(robot.wait_for_output("requested vf", 5.0)) << robot.output();
  std::this_thread::sleep_for(300ms);
  const int before = c.mtm.accepted.load();
  robot.signal(SIGTERM);
  const int code = robot.wait(15.0);
  ASSERT_EQ(code, 0) << robot.output();  // a clean signal
  EXPECT_GT(before, 50);
  const nlohmann::json s = read_json(d / "stats.json");
  EXPECT_EQ(s["fault"]["reason"], "none");
  EXPECT_EQ(s["safe_stop"]["reason"], "signal");
  EXPECT_TRUE(s["safe_stop"]["confirmed"].get<bool>()) << s["safe_stop"].dump();
  // VF teleoperation rendered a fixture on the hand before the signal (gains not all zero)...
  EXPECT_GT(c.mtm.nonzero_impedance.load(), 0) << "vf rendered nothing: the check below could not fail";
  // ...then zero gains, then held; nothing after the hold.
  const std::vector<std::string> m = c.mtm.recent_commands();
  ASSERT_GE(m.size(), 2u);
  EXPECT_EQ(m.back(), "hold");
  EXPECT_EQ(c.mtm.last_command("servo_ci")["PositionPositive"]["P"], nlohmann::json::parse("[0,0,0]"));
  EXPECT_EQ(c.mtm.last_command("servo_ci")["PositionNegative"]["P"], nlohmann::json::parse("[0,0,0]"));
  EXPECT_EQ(c.psm.last_command_name(), "hold");
  EXPECT_GE(c.psm.voids.load(), 1);
  // The PSM's: a goal at its measured joints, then the holds.
  const std::vector<std::string> p = c.psm.recent_commands();
  auto last_goal = std::find(p.rbegin(), p.rend(), "servo_jp");
  ASSERT_NE(last_goal, p.rend());
  EXPECT_TRUE(std::all_of(p.rbegin(), last_goal, [](const std::string& n) { return n == "hold"; }));
  EXPECT_NE(last_goal, p.rbegin());
}

TEST(DvrkSafety, WithoutAForceSensorNothingClosesALoopOnForce) {
  Console c;
  int code = 0;
  for (const char* scenario : {"trace", "explore"}) {
    const std::string out = testing::run_command(std::string(VFREG_ROBOT) + c.arms() + " --scenario " +
                                                     scenario + " --no-realtime --ready-timeout 1",
                                                 &code);
    EXPECT_EQ(code, 2) << out;
    EXPECT_NE(out.find("--ati"), std::string::npos) << out;
  }
  const fs::path d = temp_dir("dvrk", "no_sensor");
  testing::ChildProcess robot(std::string(VFREG_ROBOT) + c.arms() + testing::tolerant_config(d) +
                                  " --scenario hold --console --no-realtime --stats " +
                                  (d / "stats.json").string(),
                              d / "out.log");
  ASSERT_TRUE(robot.wait_for_output("vfreg-robot console:", 20.0)) << robot.output();
  robot.write_line("vf");
  ASSERT_TRUE(robot.wait_for_output("vf: refused", 5.0)) << robot.output();
  EXPECT_NE(robot.output().find("force sensor"), std::string::npos) << robot.output();
  robot.write_line("status");
  ASSERT_TRUE(robot.wait_for_output("behavior hold", 5.0)) << robot.output();
  robot.write_line("quit");
  ASSERT_EQ(robot.wait(15.0), 0) << robot.output();
  const nlohmann::json s = read_json(d / "stats.json");
  EXPECT_EQ(s["behaviours_refused"].get<int>(), 1);
  EXPECT_EQ(s["safe_stop"]["reason"], "end");
}

// `hold` holds the measured pose stiffly whatever the sensor reads below the force limit.
TEST(DvrkSafety, HoldDoesNotYieldToASensedWrench) {
  Console c;
  Wrench w;
  w.force = Vec3(0.2, -0.1, -0.7);
  c.ft.set_wrench(w);
  const Vec3 p0 = tip(c.psm);
  const fs::path d = temp_dir("dvrk", "stiff_hold");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) +
          " --scenario hold --duration-s 4 --no-realtime --report " + (d / "report.json").string(),
      &code);
  // A sanitizer build's loops may overrun into a FAULT (the machine's, not the arm's): the
  // hold's drift is what counts here, and it is reported either way.
  ASSERT_TRUE(code == 0 || (code == 6 && read_json(d / "report.json")["fault"] == "overruns")) << out;
  std::printf("hold drift under the wrench: %.4f mm\n", (tip(c.psm) - p0).norm() * 1e3);
  EXPECT_LT((tip(c.psm) - p0).norm() * 1e3, 0.5);
  EXPECT_LT(read_json(d / "report.json")["hold"]["slave_drift_mm"].get<double>(), 0.5);
}

// A second sender on the console's port (another streamer, a stray script) is not the console:
// its datagrams are counted and dropped, nothing is sent to it, and the arm stays where it is.
TEST(DvrkSafety, AForeignSenderCannotMoveTheArm) {
  Console c;
  const Vec3 p0 = tip(c.psm);
  const fs::path d = temp_dir("dvrk", "foreign");
  BackgroundRobot robot(c.flags() + testing::tolerant_config(d) +
                                   " --dvrk-peer 127.0.0.1 --scenario hold --duration-s 3 --no-realtime --stats " +
                                   (d / "stats.json").string(), c.psm);
  {
    FakeStreamer intruder(FakeStreamer::Arm::psm, c.psm_port);  // its joints elsewhere
    intruder.set_joints((Vec6() << 0.3, -0.2, 0.15, 0.5, 0.2, -0.1).finished());
    std::this_thread::sleep_for(1s);
    EXPECT_EQ(intruder.accepted.load(), 0) << "a command went to the foreign sender";
  }
  robot.join();
  ASSERT_EQ(robot.code, 0) << robot.out;
  const nlohmann::json s = read_json(d / "stats.json");
  EXPECT_EQ(s["fault"]["reason"], "none");
  EXPECT_GT((*device(s, "PSM1"))["foreign"].get<long>(), 100);
  EXPECT_LT((tip(c.psm) - p0).norm() * 1e3, 0.05);
}

// The console's period is measured from its own timestamps: a streamer at the dVRK examples'
// 0.01 s loses nothing, and the stats say 0.01 s.
TEST(DvrkHold, TheConsolesPeriodIsMeasuredNotAssumed) {
  Console c(0.01);
  const fs::path d = temp_dir("dvrk", "period");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) +
          " --dvrk-command-rate 100 --scenario hold --duration-s 3 --no-realtime --stats " +
          (d / "stats.json").string(),
      &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json s = read_json(d / "stats.json");
  const nlohmann::json& psm = *device(s, "PSM1");
  EXPECT_NEAR(psm["period_s"].get<double>(), 0.01, 0.001) << psm.dump();
  // Six datagrams a period. Assumed at 2 ms, four of every five periods would count as lost;
  // measured, only what the machine's stalls kept the fake from sending.
  const double periods = psm["received"].get<double>() / 6.0;
  EXPECT_GT(periods, 100.0);
  EXPECT_LT(psm["lost"].get<double>(), 0.25 * periods) << psm.dump();
}

// At ready, vfreg's PSM kinematics (--psm-tool) must put the tip where the console's own tool
// definition does: 5 mm apart is another instrument, exit 4 naming it; the right one runs.
TEST(DvrkHold, AnInstrumentThatIsNotTheOneConfiguredIsExitFour) {
  Console c;
  c.psm.tool_offset_m = 0.005;
  int code = 0;
  std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + c.flags() + " --scenario hold --duration-s 1 --no-realtime", &code);
  EXPECT_EQ(code, 4) << out;
  EXPECT_NE(out.find("LARGE_NEEDLE_DRIVER_400006"), std::string::npos) << out;
  EXPECT_NE(out.find("5.0 mm"), std::string::npos) << out;
  EXPECT_NE(out.find("--psm-tool"), std::string::npos) << out;
  EXPECT_EQ(c.psm.accepted.load(), 0) << "nothing is commanded before the check";
  c.psm.tool_offset_m = 0.0;
  const fs::path d = temp_dir("dvrk", "instrument");
  out = testing::run_command(std::string(VFREG_ROBOT) + c.flags() + testing::tolerant_config(d) +
                                 " --psm-tool LARGE_NEEDLE_DRIVER --scenario hold --duration-s 1 --no-realtime",
                             &code);
  // The right instrument passes the check and the run goes on (what it does after is other
  // tests' business: a sanitizer build's loops may overrun into a FAULT).
  EXPECT_NE(code, 4) << out;
  EXPECT_NE(out.find("devices ready"), std::string::npos) << out;
  EXPECT_EQ(out.find("is --psm-tool the instrument"), std::string::npos) << out;
  out = testing::run_command(std::string(VFREG_ROBOT) + c.flags() + " --psm-tool SCALPEL --scenario hold",
                             &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("PROGRASP_FORCEPS_400093"), std::string::npos) << out;
}

}  // namespace
}  // namespace vfreg::robot
