// The example dVRK console configuration and vfreg-robot profiles in share/ (ctest -R dvrk): the
// streamers stream what the dVRK backend reads, take what it sends, to the ports the profile
// listens on; the profiles load and validate.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "config.hpp"

namespace vfreg::robot::app {
namespace {

const std::string kShare = VFREG_SHARE_DIR;

nlohmann::json read_commented_json(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);  // as jsoncpp takes it
}

std::map<std::string, std::string> commands(const nlohmann::json& list) {
  std::map<std::string, std::string> m;
  for (const auto& c : list) m[c["name"]] = c["type"];
  return m;
}

TEST(ShippedDvrkConfig, StreamersCarryWhatTheBackendReadsAndSends) {
  const nlohmann::json psm = read_commented_json(kShare + "/dvrk/streamer-vfreg-PSM1.json");
  const nlohmann::json mtm = read_commented_json(kShare + "/dvrk/streamer-vfreg-MTMR.json");
  const auto psm_read = commands(psm["read-commands"]), mtm_read = commands(mtm["read-commands"]);
  EXPECT_EQ(psm_read.at("measured_js"), "prmStateJoint");
  EXPECT_EQ(psm_read.at("measured_cp"), "prmPositionCartesianGet");
  EXPECT_EQ(psm_read.at("local/measured_cp"), "prmPositionCartesianGet");  // the instrument check
  EXPECT_EQ(psm["void-commands"], nlohmann::json::parse(R"(["hold"])"));  // the safe stop
  EXPECT_EQ(mtm["void-commands"][0], "hold");
  EXPECT_EQ(psm_read.at("setpoint_cp"), "prmPositionCartesianGet");
  EXPECT_EQ(psm_read.at("measured_cv"), "prmVelocityCartesianGet");
  EXPECT_EQ(psm_read.at("operating_state"), "prmOperatingState");
  EXPECT_EQ(commands(psm["write-commands"]).at("servo_jp"), "prmPositionJointSet");
  EXPECT_EQ(commands(psm["write-commands"]).at("servo_cp"), "prmPositionCartesianSet");
  EXPECT_EQ(mtm_read.at("measured_cp"), "prmPositionCartesianGet");
  EXPECT_EQ(mtm_read.at("operating_state"), "prmOperatingState");
  EXPECT_EQ(mtm_read.at("measured_js"), "prmStateJoint");  // for servo_jf
  EXPECT_EQ(commands(mtm["write-commands"]).at("servo_jf"), "prmForceTorqueJointSet");
  EXPECT_EQ(commands(mtm["write-commands"]).at("servo_ci"), "prmCartesianImpedance");
  // The manager loads both, connected to the arms, at the rate the profile sends at.
  const nlohmann::json manager = read_commented_json(kShare + "/dvrk/manager-vfreg-PSM1-MTMR.json");
  std::set<std::string> files, arms;
  for (const auto& c : manager["components"]) {
    files.insert(c["configure-parameter"]);
    EXPECT_DOUBLE_EQ(c["constructor-arg"]["Period"].get<double>(), 0.002);
  }
  for (const auto& c : manager["connections"]) arms.insert(c["provided"]["component"]);
  EXPECT_EQ(files, (std::set<std::string>{"streamer-vfreg-PSM1.json", "streamer-vfreg-MTMR.json"}));
  EXPECT_EQ(arms, (std::set<std::string>{"PSM1", "MTMR"}));

  RobotConfig c;
  load_toml(kShare + "/vfreg-robot/dvrk-PSM1-MTMR.toml", c);
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(c.backend, "dvrk");
  EXPECT_EQ(c.dvrk_psm_listen, psm["ip"].get<std::string>() + ":" + psm["port"].get<std::string>());
  EXPECT_EQ(c.dvrk_mtm_listen, mtm["ip"].get<std::string>() + ":" + mtm["port"].get<std::string>());
  EXPECT_DOUBLE_EQ(c.dvrk_period_s, 0.002);
  EXPECT_DOUBLE_EQ(c.dvrk_command_rate_hz, 1.0 / 0.002);
}

TEST(ShippedDvrkConfig, StageProfileLoads) {
  RobotConfig c;
  load_toml(kShare + "/vfreg-robot/cartesian-stage.toml", c);
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(c.backend, "cartesian");
  EXPECT_EQ(c.stage, "127.0.0.1:47300");
}

}  // namespace
}  // namespace vfreg::robot::app
