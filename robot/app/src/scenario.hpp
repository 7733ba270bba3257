#pragma once
// The scenarios of vfreg-robot (explore, trace, full, hold) on a validated configuration; returns
// the process's exit code.

#include "config.hpp"

namespace vfreg::robot::app {
int run(const RobotConfig& config);
}
