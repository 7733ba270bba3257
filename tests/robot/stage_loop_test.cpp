// vfreg-robot --backend cartesian as a whole (ctest -R stage): the real process against
// vfreg-stage-sim over a real socket — a clean hold, an exploration that finds what the
// in-process simulator finds, and feedback going silent mid-run (FAULT, exit 6).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "robot/loopback.hpp"
#include "support/command.hpp"
#include "support/files.hpp"
#include "support/cycle_stats.hpp"

namespace vfreg::robot {
namespace {

namespace fs = std::filesystem;
using vfreg::testing::read_json;
using vfreg::testing::temp_dir;

// vfreg-stage-sim on a free loopback port for the length of a test.
struct StageSim {
  int port = testing::free_udp_port();
  int code = -1;
  std::string out;
  std::thread thread;
  explicit StageSim(const std::string& args) {
    thread = std::thread([this, args] {
      out = testing::run_command(std::string(VFREG_STAGE_SIM) + " --listen 127.0.0.1:" +
                                     std::to_string(port) + " --idle-exit 0.5" + args,
                                 &code);
    });
  }
  ~StageSim() { thread.join(); }
  std::string flags() const {
    return " --backend cartesian --stage 127.0.0.1:" + std::to_string(port);  // the slave follows
  }
};

TEST(StageLoop, CleanHoldOverTheStageProtocol) {
  StageSim sim(" --duration-s 6");
  const fs::path d = temp_dir("stage", "hold");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + sim.flags() + testing::tolerant_config(d) + " --scenario hold --duration-s 2 --no-realtime --stats " +
          (d / "stats.json").string() + " --report " + (d / "report.json").string(),
      &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json s = read_json(d / "stats.json"), r = read_json(d / "report.json");
  EXPECT_EQ(s["fault"]["reason"], "none");
  testing::expect_no_allocation_or_lock_in_cycles(s);
  ASSERT_EQ(s["devices"].size(), 1u);
  const nlohmann::json& stage = s["devices"][0];
  EXPECT_EQ(stage["name"], "stage");
  EXPECT_GT(stage["received"].get<long>(), 1000);
  EXPECT_EQ(stage["malformed"].get<long>(), 0);
  EXPECT_NEAR(stage["rate_hz"].get<double>(), 1000.0, 300.0);
  EXPECT_LT(r["hold"]["slave_drift_mm"].get<double>(), 0.05);
  for (int i = 0; i < 3; ++i)  // above the tissue: the sensor's noise only (Nano17, 1/160 N)
    EXPECT_NEAR(r["hold"]["force_mean_N"][i].get<double>(), 0.0, 0.01);
}

TEST(StageLoop, ExplorationOverTheSocketFindsTheSurface) {
  StageSim sim(" --duration-s 60");
  const fs::path d = temp_dir("stage", "explore");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + sim.flags() + testing::tolerant_config(d) +
          " --scenario explore --scan-region 10,10,30,20 --scan-spacing 5 --duration-s 30 --no-realtime"
          " --report " + (d / "report.json").string(),
      &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json e = read_json(d / "report.json")["explore"];
  EXPECT_TRUE(e["completed"].get<bool>());
  EXPECT_GT(e["contacts"].get<int>(), 50);
  EXPECT_NEAR(e["contact_force_mean_N"].get<double>(), 0.7, 0.05);
  EXPECT_LT(e["surface_rms_mm"].get<double>(), 0.2);  // the contacts lie on the true surface
  EXPECT_NEAR(e["stiffness_N_m"].get<double>(), 500.0, 50.0);
}

TEST(StageLoop, FeedbackGoingSilentEndsInFaultWithExitSix) {
  StageSim sim(" --duration-s 6 --silent-after 1");
  const fs::path d = temp_dir("stage", "silent");
  int code = 0;
  const std::string out = testing::run_command(
      std::string(VFREG_ROBOT) + sim.flags() + " --scenario hold --duration-s 4 --no-realtime --stats " +
          (d / "stats.json").string(),
      &code);
  ASSERT_EQ(code, 6) << out;
  const nlohmann::json s = read_json(d / "stats.json");
  const std::string fault = s["fault"]["reason"];
  EXPECT_TRUE(fault == "stale_slave" || fault == "stale_sensor") << fault;
  EXPECT_GE(s["devices"][0]["stale_trips"].get<long>(), 1);
}

TEST(StageLoop, StageSimRefusesBadFlags) {
  int code = 0;
  std::string out = testing::run_command(std::string(VFREG_STAGE_SIM) + " --placement 1,2", &code);
  EXPECT_EQ(code, 2) << out;
  out = testing::run_command(std::string(VFREG_STAGE_SIM) + " --phantom /nonexistent.ply --duration-s 1", &code);
  EXPECT_EQ(code, 3) << out;
  out = testing::run_command(std::string(VFREG_STAGE_SIM) + " --listen nowhere --duration-s 1", &code);
  EXPECT_EQ(code, 2) << out;
}

}  // namespace
}  // namespace vfreg::robot
