#pragma once
// vfreg-robot's configuration: a TOML file (keys are the flags' names with '_') read first, then
// the flags on top, both made from one table of keys (robot_keys). Every value is validated with
// an error naming it (ConfigError: exit 2).

#include <array>
#include <string>

#include "vfreg/config/key_table.hpp"

namespace vfreg::robot::app {

using ConfigError = vfreg::config::ConfigError;

struct OperatorConfig {
  double speed_mm_s = 8.0;  // along the curve, in the slave's space
  double lag_s = 0.15;
  double tremor_mm = 0.15;  // at the master
  double wander_mm = 4.0;   // slow drift at the master (OU standard deviation)
  double wander_tau_s = 0.6;
  double slowdown_mm = 10.0;  // speed-accuracy trade-off, at the master
  unsigned seed = 1;
};

// The raster reference's speed governor (robot/planning/scan_governor.hpp).
struct ScanGovernorConfig {
  bool on = true;
  double force_N = 0.3;      // normal-force error that alone slows to the least speed
  double tracking_mm = 2.0;  // tangential tracking error that alone slows to it
  double min_speed = 0.2;    // the least speed, a fraction of --scan-speed
  double dead_band = 0.5;    // errors under this fraction of their tolerance: full speed
  double arrive_mm = 0.5;    // at each turn point the reference waits for the probe this close
  double slow_down_rate_1_s = 4.0;  // the fraction falls by at most this per second
  double speed_up_rate_1_s = 5.0;   // and rises by at most this per second
};

// How `explore` (and `full`) explore (issue 29): the raster of Fig. 12a, or touches chosen from the
// provisional versions' confidence until the curve's predicted error reaches the target.
struct ExploreConfig {
  std::string method = "raster";  // raster | adaptive (adaptive: needs --server and --model)
  double target_error_mm = 0.5;   // adaptive: stop once the curve's p95 confidence is this
  double budget_s = 300.0;        // adaptive: exploration time at most (loop time)
  double batch_s = 0.0;           // raster: send the contacts so far as a provisional batch this
                                  // often (loop time; 0: none). Adaptive sends one per touch
  double upload_spacing_mm = 0.0;  // adaptive: contacts sent thinned to this density (0: all)
  double seed_spacing_mm = 15.0;  // adaptive: first a raster this coarse over the region, for
                                  // the pose; 0: a cross through its middle instead
};

struct RobotConfig {
  std::string backend = "sim";  // sim | dvrk | cartesian
  std::string slave;            // psm | stage; empty: the backend's (cartesian: stage, else psm)
  std::string scenario = "explore";  // explore | trace | full | hold
  std::string phantom;               // deformed tissue mesh (mm); empty: the generated phantom
  std::string true_curve;            // the path the operator aims at (mm); empty: generated
  double scan_spacing_mm = 5.0;
  double scan_speed_mm_s = 10.0;
  std::array<double, 4> scan_region_mm{0, 0, 0, 0};  // x0 y0 x1 y1 (phantom frame); 0s: bounds
  double scan_margin_mm = 5.0;                       // kept clear of the tissue's edge
  ScanGovernorConfig governor;
  ExploreConfig exploration;
  double duration_s = 0.0;  // stop after this much loop time; 0: when the scenario ends
  std::string out_scan, out_plan, record, report, stats;
  std::string server, model, token_file, tls_ca;
  bool vf = true;
  double force_N = 0.7;
  double scale = 0.2;
  double tissue_stiffness_N_m = 500.0;  // the simulated tissue
  double stiffness_N_m = 0.0;           // what the robot assumes; 0: estimate on the approach
  std::array<double, 3> placement_mm{0, 0, 0};  // extra offset of the tissue in the task frame
  double placement_yaw_deg = 0.0;
  bool realtime = true;        // ask for SCHED_FIFO, mlockall, affinity
  std::string clock = "wall";  // wall | sim: the loops' clock (sim: simulated devices only)
  int rt_cpu = -1;             // the loops' core; -1: the last (vfreg-server --rt-cpu)
  bool console = false;        // hold: commands from stdin (console.hpp)
  double trace_trim_mm = 5.0;  // ends of the curve left out of the tracking RMS
  double watch_backoff_s = 0.2;
  double update_timeout_s = 120.0;    // `full`: how long to wait for the server's update
  int stale_cycles = 20;              // device data unchanged this many cycles: FAULT
  double force_limit_N = 3.0;         // sensed contact force past this: FAULT force_limit
  double master_force_limit_N = 4.0;  // force rendered to the surgeon's hand is capped here
  double safe_stop_timeout_s = 1.0;   // the safe stop waits this long for the devices' holds
  // Master–slave registration: the master base's rotation into the slave's task frame, as
  // roll, pitch, yaw about x, y, z (degrees, applied z·y·x), as the dVRK console's.
  std::array<double, 3> registration_rpy_deg{0, 0, 0};
  OperatorConfig op;
  std::string log_level = "info";
  // Hardware (--backend dvrk | cartesian).
  std::string dvrk_psm_listen, dvrk_mtm_listen;  // HOST:PORT the console's streamers send to
  double dvrk_command_rate_hz = 500.0;  // commands a second at most (the streamer's 1/Period)
  double dvrk_period_s = 0.0;           // the streamers' Period, for the loss count; 0: measured
  std::string dvrk_peer;                // the console's IP: datagrams from elsewhere are dropped
  std::string psm_tool = "LARGE_NEEDLE_DRIVER_400006";  // the PSM's instrument (its kinematics)
  std::string dvrk_mtm_effort = "ci";  // ci: servo_ci (the console renders Algorithm 1);
                                       // jf: servo_jf = J_vᵀ·f from the MTM's DH table
  std::string ati;                     // HOST:PORT of a Net F/T
  double ati_counts_per_force = 0.0, ati_counts_per_torque = 0.0;  // or the calibration file:
  std::string ati_calibration;                                     // the sensor's netftapi2.xml
  bool ati_bias = false;                                           // bias the sensor at start
  std::array<double, 6> ati_tool{0, 0, 0, 0, 0, 0};  // probe tip in the sensor frame: mm, deg (xyz)
  std::string ati_mount = "tool";  // tool: turns with the tool (PSM); base: fixed axes (stage)
  std::string stage;               // HOST:PORT of a Cartesian stage (docs/stage-protocol.md)
  double stale_s = 0.05;           // a device silent this long is stale
  double ready_timeout_s = 30.0;   // how long to wait for the arms to be ready
};

// Every key of `c`: its TOML name, flag and help (the flags, the file and --help are made from it).
// The defaults are c's values now; `c` must outlive the table.
config::KeyTable robot_keys(RobotConfig& c);
// Reads `path` into `c` (unknown keys and wrong types are ConfigErrors naming the key).
void load_toml(const std::string& path, RobotConfig& c);
// Fills what depends on other values (the slave from the backend). Before validate().
void apply_defaults(RobotConfig& c);
// Checks every value; throws ConfigError naming the first bad one.
void validate(const RobotConfig& c);

}  // namespace vfreg::robot::app
