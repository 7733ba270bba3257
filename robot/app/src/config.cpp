#include "config.hpp"

#include "vfreg/robot/control/psm_kinematics.hpp"
#include "vfreg/robot/rt/executive.hpp"

#include <cmath>

namespace vfreg::robot::app {
namespace {

void positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(std::string(name) + ": must be > 0");
}
void non_negative(double v, const char* name) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw ConfigError(std::string(name) + ": must be >= 0");
}

void validate_hardware(const RobotConfig& c) {
  const bool hw = c.backend != "sim";
  // Hardware keeps its own time: a simulated clock would run the loops faster than the devices.
  if (hw && c.clock == "sim")
    throw ConfigError("--clock sim: only with --backend sim (hardware runs on the wall clock)");
  if (c.backend == "dvrk" && c.dvrk_psm_listen.empty())
    throw ConfigError(
        "--backend dvrk: needs --dvrk-psm-listen HOST:PORT (the PSM streamer's ip/port)");
  if (c.backend == "dvrk" && c.slave != "psm")
    throw ConfigError("--backend dvrk: the slave is the PSM");
  if (c.backend == "cartesian" && c.stage.empty())
    throw ConfigError("--backend cartesian: needs --stage HOST:PORT");
  if (c.backend == "cartesian" && c.slave != "stage")
    throw ConfigError("--backend cartesian: the slave is the stage (--slave stage)");
  if (c.backend != "dvrk" && !c.dvrk_psm_listen.empty())
    throw ConfigError("--dvrk-psm-listen: only with --backend dvrk");
  if (!hw && !c.dvrk_mtm_listen.empty())
    throw ConfigError("--dvrk-mtm-listen: only with --backend dvrk or cartesian");
  if (c.backend != "cartesian" && !c.stage.empty())
    throw ConfigError("--stage: only with --backend cartesian");
  if (!hw && !c.ati.empty()) throw ConfigError("--ati: only with --backend dvrk or cartesian");
  const bool counts = c.ati_counts_per_force != 0.0 || c.ati_counts_per_torque != 0.0;
  if (!c.ati.empty()) {
    if (counts && !c.ati_calibration.empty())
      throw ConfigError("--ati: give the counts or --ati-calibration, not both");
    if (!counts && c.ati_calibration.empty())
      throw ConfigError(
          "--ati: needs --ati-counts-per-force and --ati-counts-per-torque, or --ati-calibration");
    if (counts) {
      positive(c.ati_counts_per_force, "--ati-counts-per-force");
      positive(c.ati_counts_per_torque, "--ati-counts-per-torque");
    }
  } else if (counts || !c.ati_calibration.empty() || c.ati_bias) {
    throw ConfigError("--ati-*: needs --ati HOST:PORT");
  }
  if (c.dvrk_mtm_effort != "ci" && c.dvrk_mtm_effort != "jf")
    throw ConfigError("--dvrk-mtm-effort: '" + c.dvrk_mtm_effort + "' is not ci or jf");
  if (c.ati_mount != "tool" && c.ati_mount != "base")
    throw ConfigError("--ati-mount: '" + c.ati_mount + "' is not tool or base");
  for (double v : c.ati_tool)
    if (!std::isfinite(v)) throw ConfigError("ati_tool: not finite");
  positive(c.dvrk_command_rate_hz, "dvrk_command_rate");
  if (c.dvrk_command_rate_hz > 2000.0) throw ConfigError("dvrk_command_rate: at most 2000 Hz");
  non_negative(c.dvrk_period_s, "dvrk_period");
  if (!c.dvrk_peer.empty() && c.backend != "dvrk")
    throw ConfigError("--dvrk-peer: only with --backend dvrk");
  positive(c.stale_s, "stale");
  positive(c.ready_timeout_s, "ready_timeout");
  // Force control needs a force sensor: the dVRK streams none of its own.
  if (c.backend == "dvrk" && c.ati.empty() && c.scenario != "hold")
    throw ConfigError("--scenario " + c.scenario +
                      " with --backend dvrk: needs a force sensor, --ati (the PSM has none; "
                      "this scenario closes a loop on force)");
}

}  // namespace

config::KeyTable robot_keys(RobotConfig& c) {
  using config::BoolStyle;
  using config::Where;
  constexpr Where file = Where::file_only;
  config::KeyTable t;
  // Flags, in --help's order.
  t.add(c.backend, {.toml = "backend", .help = "sim | dvrk | cartesian"})
      .add(c.slave, {.toml = "slave", .help = "psm | stage (cartesian: stage)"})
      .add(c.dvrk_psm_listen,
           {.toml = "dvrk_psm_listen", .help = "HOST:PORT the PSM's streamer sends to"})
      .add(c.dvrk_mtm_listen,
           {.toml = "dvrk_mtm_listen", .help = "HOST:PORT the MTM's streamer sends to"})
      .add(c.dvrk_mtm_effort,
           {.toml = "dvrk_mtm_effort", .help = "ci (servo_ci) | jf (servo_jf = Jᵀ·f)"})
      .add(c.psm_tool,
           {.toml = "psm_tool",
            .help = "the PSM's instrument: LARGE_NEEDLE_DRIVER_400006 | PROGRASP_FORCEPS_400093"})
      .add(c.dvrk_peer,
           {.toml = "dvrk_peer", .help = "the console's IP; others' datagrams are dropped"})
      .add(c.dvrk_command_rate_hz,
           {.toml = "dvrk_command_rate", .help = "dVRK commands a second at most"})
      .add(c.ati, {.toml = "ati", .help = "the Net F/T's HOST[:PORT] (RDT, default port 49152)"})
      .add(c.ati_counts_per_force, {.toml = "ati_counts_per_force", .help = "Net F/T counts per N"})
      .add(c.ati_counts_per_torque,
           {.toml = "ati_counts_per_torque", .help = "Net F/T counts per N·m"})
      .add(c.ati_calibration, {.toml = "ati_calibration", .help = "the sensor's netftapi2.xml"})
      .add(c.ati_bias, {.toml = "ati_bias", .help = "bias the Net F/T at start"})
      .add(c.ati_mount,
           {.toml = "ati_mount", .help = "tool (turns with the tool) | base (fixed axes)"})
      .add(c.stage, {.toml = "stage", .help = "the Cartesian stage's HOST:PORT"})
      .add(c.ready_timeout_s, {.toml = "ready_timeout", .help = "seconds to wait for the devices"})
      .add(c.scenario, {.toml = "scenario", .help = "explore | trace | full | hold"})
      .add(c.phantom, {.toml = "phantom", .help = "the deformed tissue mesh (mm)"})
      .add(c.true_curve, {.toml = "true_curve", .help = "the path the operator aims at (mm)"})
      .add(c.scan_spacing_mm, {.toml = "scan_spacing", .help = "raster line spacing, mm"})
      .add(c.scan_speed_mm_s, {.toml = "scan_speed", .help = "scan speed, mm/s"})
      .add(c.exploration.method,
           {.toml = "explore", .help = "raster (Fig. 12a) | adaptive (touches chosen from the "
                                       "provisional versions' confidence; needs --server)"})
      .add(c.exploration.target_error_mm,
           {.toml = "target_error_mm",
            .help = "adaptive: stop at this predicted curve error (p95 of its confidence), mm"})
      .add(c.exploration.budget_s,
           {.toml = "explore_budget_s", .help = "adaptive: exploration time at most, s"})
      .add(c.exploration.upload_spacing_mm,
           {.toml = "upload_spacing_mm",
            .help = "adaptive: send the contacts thinned to one per cube of this side, mm (0: all)"})
      .add(c.exploration.seed_spacing_mm,
           {.toml = "seed_spacing_mm",
            .help = "adaptive: first a raster this coarse over the region, mm (0: a cross)"})
      .add(c.exploration.batch_s,
           {.toml = "batch_s",
            .help = "raster with --server: send the contacts as a provisional batch this often, "
                    "s (0: none)"})
      .add(c.governor.on, {.toml = "scan_governor",
                           .help = "slow the scan's reference where the force or tracking error "
                                   "grows (off: constant speed)",
                           .bools = BoolStyle::on_off})
      .add(c.governor.force_N,
           {.toml = "scan_governor_force", .help = "force error that slows it most, N"})
      .add(c.governor.tracking_mm, {.toml = "scan_governor_tracking",
                                    .help = "tangential tracking error that slows it most, mm"})
      .add(c.governor.min_speed, {.toml = "scan_governor_min_speed",
                                  .help = "its least speed, a fraction of --scan-speed"})
      .add(c.governor.dead_band,
           {.toml = "scan_governor_dead_band",
            .help = "errors under this fraction of their tolerance keep full speed"})
      .add(c.governor.arrive_mm,
           {.toml = "scan_governor_arrive",
            .help = "at each line's end the reference waits for the probe this close, mm (0: no "
                    "wait)"})
      .add(c.governor.slow_down_rate_1_s, {.toml = "scan_governor_slow_down",
                                           .help = "its speed fraction falls at most this per s"})
      .add(c.governor.speed_up_rate_1_s,
           {.toml = "scan_governor_speed_up", .help = "and rises at most this per s"})
      .add(c.scan_region_mm,
           {.toml = "scan_region",
            .help = "the raster's region in mm (tissue frame); 0s: the tissue's bounds",
            .value_name = "x0,y0,x1,y1"})
      .add(c.duration_s, {.toml = "duration_s", .help = "stop after this loop time"})
      .add(c.out_scan, {.toml = "out_scan", .help = "contact points (mm, tissue frame)"})
      .add(c.out_plan,
           {.toml = "out_plan", .help = "the raster's waypoints (mm, tissue frame), CSV"})
      .add(c.server, {.toml = "server", .help = "vfreg-server HOST:PORT"})
      .add(c.model, {.toml = "model", .help = "the model whose fixture to run"})
      .add(c.token_file, {.toml = "token_file", .help = "bearer token file"})
      .add(c.tls_ca, {.toml = "tls_ca", .help = "CA file (PEM) for a TLS server"})
      .add(c.vf, {.toml = "vf", .help = "the master's fixtures", .bools = BoolStyle::on_off})
      .add(c.record, {.toml = "record", .help = "recording CSV"})
      .add(c.report, {.toml = "report", .help = "scenario results, JSON"})
      .add(c.stats, {.toml = "stats", .help = "loop statistics, JSON"})
      .add(c.force_N, {.toml = "force", .help = "contact force the slave holds on the tissue, N"})
      .add(c.op.seed, {.toml = "operator.seed", .help = "the simulated operator's seed"})
      .add(c.op.speed_mm_s, {.toml = "operator.speed", .help = "mm/s along the curve"})
      .add(c.force_limit_N,
           {.toml = "force_limit", .help = "sensed contact force that trips FAULT, N"})
      .add(c.master_force_limit_N,
           {.toml = "master_force_limit", .help = "cap on the force rendered to the hand, N"})
      .add(c.registration_rpy_deg,
           {.toml = "registration_rpy",
            .help = "master base to slave task frame, degrees (applied z·y·x)",
            .value_name = "roll,pitch,yaw"})
      .add(c.rt_cpu,
           {.toml = "rt_cpu",
            .help = "the loops' core (-1: the last); give vfreg-server the same --rt-cpu"})
      .add(c.clock,
           {.toml = "clock",
            .help = "wall | sim: sim runs the simulators' loops as fast as the CPU allows, in a "
                    "fixed order (reproducible); hardware needs wall"})
      .add(c.realtime, {.toml = "realtime",
                        .help = "do not ask for SCHED_FIFO / mlockall / affinity",
                        .bools = BoolStyle::negated})
      .add(c.console,
           {.toml = "console",
            .help = "hold: take commands on stdin (hold follow vf safe clutch present clear "
                    "status quit)"})
      .add(c.log_level, {.toml = "log_level", .help = "trace | debug | info | warn | error"});
  // Only a file sets these.
  t.add(c.scan_margin_mm,
        {.toml = "scan_margin", .help = "kept clear of the tissue's edge, mm", .where = file})
      .add(c.scale, {.toml = "scale", .help = "master to slave motion scale", .where = file})
      .add(c.tissue_stiffness_N_m, {.toml = "tissue_stiffness",
                                    .help = "the simulated tissue's stiffness, N/m",
                                    .where = file})
      .add(c.stiffness_N_m,
           {.toml = "stiffness",
            .help = "the stiffness the robot assumes, N/m; 0: estimated on the approach",
            .where = file})
      .add(c.placement_mm, {.toml = "placement",
                            .help = "extra offset of the tissue in the task frame, mm",
                            .where = file,
                            .value_name = "x,y,z"})
      .add(c.placement_yaw_deg, {.toml = "placement_yaw",
                                 .help = "extra yaw of the tissue in the task frame, degrees",
                                 .where = file})
      .add(c.trace_trim_mm, {.toml = "trace_trim",
                             .help = "ends of the curve left out of the tracking RMS, mm",
                             .where = file})
      .add(c.watch_backoff_s, {.toml = "watch_backoff",
                               .help = "seconds between attempts to watch the fixture",
                               .where = file})
      .add(c.update_timeout_s, {.toml = "update_timeout",
                                .help = "full: seconds to wait for the server's update",
                                .where = file})
      .add(c.stale_cycles, {.toml = "stale_cycles",
                            .help = "device data unchanged this many cycles: FAULT",
                            .where = file})
      .add(c.safe_stop_timeout_s, {.toml = "safe_stop_timeout",
                                   .help = "seconds the safe stop waits for the devices' holds",
                                   .where = file})
      .add(c.dvrk_period_s, {.toml = "dvrk_period",
                             .help = "the streamers' Period, s, for the loss count; 0: measured",
                             .where = file})
      .add(c.ati_tool, {.toml = "ati_tool",
                        .help = "probe tip in the sensor frame: mm, then degrees about xyz",
                        .where = file,
                        .value_name = "x,y,z,rx,ry,rz"})
      .add(c.stale_s,
           {.toml = "stale", .help = "a device silent this long (s) is stale", .where = file})
      .add(c.op.lag_s,
           {.toml = "operator.lag_s", .help = "the simulated operator's lag, s", .where = file})
      .add(c.op.tremor_mm,
           {.toml = "operator.tremor", .help = "its tremor at the master, mm", .where = file})
      .add(c.op.wander_mm, {.toml = "operator.wander",
                            .help = "its slow drift at the master, mm (OU standard deviation)",
                            .where = file})
      .add(c.op.wander_tau_s,
           {.toml = "operator.wander_tau_s", .help = "the drift's time constant, s", .where = file})
      .add(c.op.slowdown_mm, {.toml = "operator.slowdown",
                              .help = "its speed-accuracy trade-off, at the master, mm",
                              .where = file});
  return t;
}

void load_toml(const std::string& path, RobotConfig& c) {
  robot_keys(c).read_toml(path);
}

void apply_defaults(RobotConfig& c) {
  if (c.slave.empty()) c.slave = c.backend == "cartesian" ? "stage" : "psm";
}

void validate(const RobotConfig& c) {
  if (c.backend != "sim" && c.backend != "dvrk" && c.backend != "cartesian")
    throw ConfigError("--backend: '" + c.backend + "' is not one of sim, dvrk, cartesian");
  if (c.slave != "psm" && c.slave != "stage")
    throw ConfigError("--slave: '" + c.slave + "' is not one of psm, stage");
  if (c.scenario != "explore" && c.scenario != "trace" && c.scenario != "full" &&
      c.scenario != "hold")
    throw ConfigError("--scenario: '" + c.scenario + "' is not one of explore, trace, full, hold");
  positive(c.scan_spacing_mm, "--scan-spacing");
  positive(c.scan_speed_mm_s, "--scan-speed");
  if (c.scan_speed_mm_s > 50.0) throw ConfigError("--scan-speed: at most 50 mm/s");
  non_negative(c.scan_margin_mm, "scan_margin");
  if (c.exploration.method != "raster" && c.exploration.method != "adaptive")
    throw ConfigError("--explore: '" + c.exploration.method + "' is not one of raster, adaptive");
  positive(c.exploration.target_error_mm, "--target-error-mm");
  positive(c.exploration.budget_s, "--explore-budget-s");
  non_negative(c.exploration.batch_s, "--batch-s");
  non_negative(c.exploration.seed_spacing_mm, "--seed-spacing-mm");
  non_negative(c.exploration.upload_spacing_mm, "--upload-spacing-mm");
  if (c.exploration.method == "adaptive" && (c.server.empty() || c.model.empty()))
    throw ConfigError("--explore adaptive: needs --server and --model (the provisional versions)");
  positive(c.governor.force_N, "--scan-governor-force");
  positive(c.governor.tracking_mm, "--scan-governor-tracking");
  positive(c.governor.min_speed, "--scan-governor-min-speed");
  if (c.governor.min_speed > 1.0) throw ConfigError("--scan-governor-min-speed: at most 1");
  non_negative(c.governor.dead_band, "--scan-governor-dead-band");
  if (c.governor.dead_band >= 1.0) throw ConfigError("--scan-governor-dead-band: must be below 1");
  non_negative(c.governor.arrive_mm, "--scan-governor-arrive");
  positive(c.governor.slow_down_rate_1_s, "--scan-governor-slow-down");
  positive(c.governor.speed_up_rate_1_s, "--scan-governor-speed-up");
  non_negative(c.duration_s, "--duration-s");
  for (double v : c.scan_region_mm)
    if (!std::isfinite(v)) throw ConfigError("--scan-region: not finite");
  if (c.scan_region_mm != std::array<double, 4>{0, 0, 0, 0} &&
      (c.scan_region_mm[2] <= c.scan_region_mm[0] || c.scan_region_mm[3] <= c.scan_region_mm[1]))
    throw ConfigError("--scan-region: needs x0 < x1 and y0 < y1");
  positive(c.force_N, "--force");
  if (c.force_N > 5.0) throw ConfigError("--force: at most 5 N");
  positive(c.scale, "--scale");
  positive(c.tissue_stiffness_N_m, "tissue_stiffness");
  non_negative(c.stiffness_N_m, "stiffness");
  for (double v : c.placement_mm)
    if (!std::isfinite(v)) throw ConfigError("placement: not finite");
  if (!std::isfinite(c.placement_yaw_deg)) throw ConfigError("placement_yaw: not finite");
  non_negative(c.trace_trim_mm, "trace_trim");
  positive(c.watch_backoff_s, "watch_backoff");
  positive(c.update_timeout_s, "update_timeout");
  if (c.stale_cycles < 2) throw ConfigError("stale_cycles: must be >= 2");
  positive(c.force_limit_N, "--force-limit");
  if (c.force_N >= c.force_limit_N)
    throw ConfigError("--force: must be below --force-limit (" + std::to_string(c.force_limit_N) +
                      " N)");
  positive(c.master_force_limit_N, "--master-force-limit");
  positive(c.safe_stop_timeout_s, "safe_stop_timeout");
  if (!rt::parse_clock(c.clock)) throw ConfigError("--clock: '" + c.clock + "' is not wall or sim");
  if (c.rt_cpu < -1) throw ConfigError("--rt-cpu: -1 (the last core) or a core number");
  for (double v : c.registration_rpy_deg)
    if (!std::isfinite(v)) throw ConfigError("--registration-rpy: not finite");
  positive(c.op.speed_mm_s, "operator.speed");
  positive(c.op.lag_s, "operator.lag_s");
  non_negative(c.op.tremor_mm, "operator.tremor");
  non_negative(c.op.wander_mm, "operator.wander");
  positive(c.op.wander_tau_s, "operator.wander_tau_s");
  non_negative(c.op.slowdown_mm, "operator.slowdown");
  if ((c.scenario == "full") && (c.server.empty() || c.model.empty()))
    throw ConfigError("--scenario full: needs --server and --model");
  if (!c.model.empty() && c.server.empty()) throw ConfigError("--model: needs --server");
  try {
    (void)PsmKinematics::for_tool(c.psm_tool);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--psm-tool: ") + e.what());
  }
  validate_hardware(c);
}

}  // namespace vfreg::robot::app
