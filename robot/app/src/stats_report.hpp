#pragma once
// What --stats and --report say about a run: each loop's timing beside the baseline's, the
// fault (reason, when, which loop), the safe stop, what the supervisor and the link refused,
// the devices, and what the system granted. Not real-time.

#include <nlohmann/json.hpp>
#include <string>

#include "backend.hpp"
#include "robot_process.hpp"
#include "server_link.hpp"
#include "vfreg/robot/rt/process_setup.hpp"

namespace vfreg::robot::app {

nlohmann::json loop_json(const rt::LoopStats& s);
nlohmann::json fault_json(RobotProcess& robot);
nlohmann::json safe_stop_json(const SafeStopReport& r);
// The fixture the loops render at the end, and the versions the link would not render (the
// latest suspect ones, with how many came before them).
nlohmann::json fixture_json(RobotProcess& robot, const ServerLink* link);

struct CycleCountsBefore {  // the interposer's counts when the loops started
  std::uint64_t allocations = 0, locks = 0;
};

nlohmann::json stats_json(RobotProcess& robot, Backend& backend, const ServerLink* link,
                          const SafeStopReport& stopped, const CycleCountsBefore& before,
                          const rt::ProcessGrants& granted);

void write_json(const std::string& path, const nlohmann::json& j);  // throws naming the file

}  // namespace vfreg::robot::app
