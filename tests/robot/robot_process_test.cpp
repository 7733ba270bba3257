// vfreg-robot as a whole: the binary links no registration engine; a short explore in simulation
// with zero allocations in cycles; bad configuration → exit 2; a stalled backend → FAULT (exit 6);
// the full scenario against the real server on loopback.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "robot_process.hpp"
#include "support/server_process.hpp"
#include "vfreg/geometry/primitives.hpp"

namespace vfreg::robot::app {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vfreg_robot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(VfregRobot, LinksNeitherTbbNorCholmod) {
  int code = 0;
  const std::string libs = run(std::string("ldd ") + VFREG_ROBOT, &code);
  ASSERT_EQ(code, 0) << libs;
  EXPECT_EQ(libs.find("libtbb"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libcholmod"), std::string::npos) << libs;
  EXPECT_NE(libs.find("libgrpc"), std::string::npos);  // it does talk to the server
}

TEST(VfregRobot, BadConfigurationExits2NamingTheValue) {
  int code = 0;
  std::string out = run(std::string(VFREG_ROBOT) + " --scenario dance", &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--scenario"), std::string::npos) << out;
  const fs::path d = temp_dir("cfg");
  std::ofstream(d / "bad.toml") << "scan_spacing = -1\n";
  out = run(std::string(VFREG_ROBOT) + " --config " + (d / "bad.toml").string(), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--scan-spacing"), std::string::npos) << out;
  std::ofstream(d / "unknown.toml") << "spacing = 1\n";
  out = run(std::string(VFREG_ROBOT) + " --config " + (d / "unknown.toml").string(), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("spacing"), std::string::npos) << out;
  out = run(std::string(VFREG_ROBOT) + " --phantom " + (d / "missing.stl").string(), &code);
  EXPECT_EQ(code, 3) << out;
  fs::remove_all(d);
}

TEST(VfregRobot, ExploresThePhantomUnderForceControlWithoutAllocatingInCycles) {
  const fs::path d = temp_dir("explore");
  int code = 0;
  const std::string out =
      run(std::string(VFREG_ROBOT) + " --slave stage --scenario explore --scan-region 10,10,30,20" +
              " --scan-spacing 5 --scan-speed 10 --duration-s 60 --out-scan " +
              (d / "scan.ply").string() + " --stats " + (d / "stats.json").string() +
              " --report " + (d / "report.json").string() + " --record " + (d / "rec.csv").string(),
          &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  EXPECT_GT(r["explore"]["contacts"].get<int>(), 50);
  EXPECT_NEAR(r["explore"]["contact_force_mean_N"].get<double>(), 0.7, 0.05);
  EXPECT_LT(r["explore"]["surface_rms_mm"].get<double>(), 0.3);  // at the unloaded surface
  EXPECT_EQ(s["loops"].size(), 6u);
  for (const auto& l : s["loops"]) EXPECT_GT(l["cycles"].get<long>(), 1000) << l["name"];
  EXPECT_GT(s["baseline"]["cycles"].get<long>(), 1000);
  EXPECT_EQ(s["allocations_in_cycles"].get<long>(), 0);
  EXPECT_EQ(s["locks_in_cycles"].get<long>(), 0);
  EXPECT_EQ(s["watchdog_trips"].get<long>(), 0);
  EXPECT_TRUE(fs::file_size(d / "scan.ply") > 1000);
  fs::remove_all(d);
}

ProcessOptions small_world() {
  ProcessOptions o;
  o.psm = false;
  o.realtime = false;
  geometry::HeightFieldOptions h;
  h.size_x = h.size_y = 0.06;
  h.cells_x = h.cells_y = 6;
  o.tissue_task_m = geometry::make_height_field([](double, double) { return -0.01; }, h);
  return o;
}

TEST(RobotProcess, StalledBackendTripsTheWatchdogIntoFault) {
  RobotProcess robot(small_world());
  robot.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(robot.fault().tripped()) << rt::to_string(robot.fault().reason());
  robot.stall_slave(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(robot.fault().tripped());
  EXPECT_EQ(robot.fault().reason(), rt::FaultReason::stale_slave);
  EXPECT_EQ(robot.status().behavior, Behavior::safe);
  robot.stop();
}

TEST(RobotProcess, FrozenLoopTripsTheWatchdog) {
  RobotProcess robot(small_world());
  robot.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  robot.freeze_slave_thread(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(robot.fault().tripped());
  EXPECT_EQ(robot.fault().reason(), rt::FaultReason::loop_stopped);
  robot.freeze_slave_thread(false);
  robot.stop();
}

}  // namespace
}  // namespace vfreg::robot::app
