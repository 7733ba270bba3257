#pragma once
// What the loops hand each other every cycle, through latest-value buffers: fixed-size values in
// SI units. Master values are in the master's base frame; slave values in the slave's task frame
// (the frame the tissue is placed in: z out of the tissue, the raster in its XY plane).

#include <cstdint>

#include "vfreg/robot/estimation/contact_estimator.hpp"
#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot {

enum class Behavior : std::uint8_t { hold, follow, vf, scan, safe };
const char* to_string(Behavior b);

struct MasterState {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();  // m, m/s
  Vec3 force = Vec3::Zero();                 // what the master renders on the hand, N
  bool clutch = false;                       // pressed: the slave stays, the master moves freely
  bool operator_present = true;              // the presence pedal/sensor: false holds the slave
  double time = 0.0;
};

struct SlaveState {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();  // probe centre (encoders), task frame
  Vec3 force = Vec3::Zero();                 // sensed force on the probe, task frame, N
  Vec3 sensor_force = Vec3::Zero();          // the same as the sensor gives it (its frame)
  ContactEstimate contact;                   // task frame
  double time = 0.0;
};

struct MasterCommand {
  ImpedanceSpec spec;  // master frame; disabled: zero force
};

struct SlaveCommand {
  Vec3 x_des = Vec3::Zero();     // m, task frame
  Vec3 x_dot_ff = Vec3::Zero();  // m/s
  Vec3 n = Vec3::Zero();         // force-controlled direction (out of the surface); zero: none
  double force_N = 0.0;          // pressed along −n
  Vec3 motion_dir = Vec3::Zero();  // direction of travel (the PSM wrist optimizer's x̂_e)
};

// One contact recorded during a scan, at the unloaded surface (task frame).
struct ContactSample {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double force_N = 0.0;
  double time = 0.0;
};

// One row of the recording (the paper's rosbag): written by TeleOp at its rate.
struct RecordSample {
  double time = 0.0;
  Vec3 master_p = Vec3::Zero(), slave_p = Vec3::Zero(), slave_cmd = Vec3::Zero();
  Vec3 master_force = Vec3::Zero(), slave_force = Vec3::Zero();
  Vec3 sensor_force = Vec3::Zero();  // sensor frame (not in the CSV)
  Behavior behavior = Behavior::hold;
  int fixture_version = -1;
  bool in_contact = false, fault = false;
};

}  // namespace vfreg::robot
