#pragma once
// From vfreg-robot's configuration and its tissue to the robot process's options: the slave,
// the tissue's placement in the task frame, TeleOp's scale and master-slave registration, the
// supervisor's limits, the scan's force and its raster plan (Fig. 12a). Not real-time.

#include "config.hpp"
#include "robot_process.hpp"
#include "tissue.hpp"

namespace vfreg::robot::app {

// Throws ConfigError (a scan region that leaves nothing to scan) or InputError (--out-plan
// cannot be written).
ProcessOptions process_options(const RobotConfig& c, const Tissue& tissue, const Placement& placement);

// The master base's rotation into the task frame: roll, pitch, yaw (deg) about x, y, z, as z·y·x.
Mat3 registration(const RobotConfig& c);

}  // namespace vfreg::robot::app
