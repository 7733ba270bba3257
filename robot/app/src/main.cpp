// vfreg-robot: the robot-side process. Runs the master/slave loops (simulated devices in this
// build), renders the current fixture, explores the tissue under force control, and swaps new
// fixture versions from vfreg-server in while it runs. Exit: 0 done, 2 bad config, 3 bad input
// file, 5 server unreachable, 6 ended in FAULT (stats and report still written).

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "config.hpp"
#include "scenario.hpp"

using namespace vfreg::robot::app;

int main(int argc, char** argv) {
  RobotConfig c;
  CLI::App cli{"vfreg-robot: the real-time robot process (simulated devices)"};
  std::string config_file, vf = "on", region;
  cli.add_option("--config", config_file, "TOML file (keys: the flags' names with '_')");
  auto* o_backend = cli.add_option("--backend", c.backend, "sim | dvrk | cartesian");
  auto* o_slave = cli.add_option("--slave", c.slave, "sim: psm | stage");
  auto* o_scenario = cli.add_option("--scenario", c.scenario, "explore | trace | full | hold");
  auto* o_phantom = cli.add_option("--phantom", c.phantom, "the deformed tissue mesh (mm)");
  auto* o_curve = cli.add_option("--true-curve", c.true_curve, "the path the operator aims at (mm)");
  auto* o_spacing = cli.add_option("--scan-spacing", c.scan_spacing_mm, "raster line spacing, mm");
  auto* o_speed = cli.add_option("--scan-speed", c.scan_speed_mm_s, "scan speed, mm/s");
  auto* o_region = cli.add_option("--scan-region", region, "x0,y0,x1,y1 in mm (tissue frame)");
  auto* o_duration = cli.add_option("--duration-s", c.duration_s, "stop after this loop time");
  auto* o_out_scan = cli.add_option("--out-scan", c.out_scan, "contact points (mm, tissue frame)");
  auto* o_server = cli.add_option("--server", c.server, "vfreg-server HOST:PORT");
  auto* o_model = cli.add_option("--model", c.model, "the model whose fixture to run");
  auto* o_token = cli.add_option("--token-file", c.token_file, "bearer token file");
  auto* o_ca = cli.add_option("--tls-ca", c.tls_ca, "CA file (PEM) for a TLS server");
  auto* o_vf = cli.add_option("--vf", vf, "on | off: the master's fixtures");
  auto* o_record = cli.add_option("--record", c.record, "recording CSV");
  auto* o_report = cli.add_option("--report", c.report, "scenario results, JSON");
  auto* o_stats = cli.add_option("--stats", c.stats, "loop statistics, JSON");
  auto* o_seed = cli.add_option("--operator-seed", c.op.seed, "the simulated operator's seed");
  auto* o_op_speed = cli.add_option("--operator-speed", c.op.speed_mm_s, "mm/s along the curve");
  bool no_rt = false;
  cli.add_flag("--no-realtime", no_rt, "do not ask for SCHED_FIFO / mlockall / affinity");
  cli.add_option("--log-level", c.log_level, "trace | debug | info | warn | error");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (!config_file.empty()) {  // the file first, then the flags given on top of it
      RobotConfig from_file;
      load_toml(config_file, from_file);
      RobotConfig flags = c;
      c = from_file;
      auto given = [](CLI::Option* o) { return o->count() > 0; };
      if (given(o_backend)) c.backend = flags.backend;
      if (given(o_slave)) c.slave = flags.slave;
      if (given(o_scenario)) c.scenario = flags.scenario;
      if (given(o_phantom)) c.phantom = flags.phantom;
      if (given(o_curve)) c.true_curve = flags.true_curve;
      if (given(o_spacing)) c.scan_spacing_mm = flags.scan_spacing_mm;
      if (given(o_speed)) c.scan_speed_mm_s = flags.scan_speed_mm_s;
      if (given(o_duration)) c.duration_s = flags.duration_s;
      if (given(o_out_scan)) c.out_scan = flags.out_scan;
      if (given(o_server)) c.server = flags.server;
      if (given(o_model)) c.model = flags.model;
      if (given(o_token)) c.token_file = flags.token_file;
      if (given(o_ca)) c.tls_ca = flags.tls_ca;
      if (given(o_record)) c.record = flags.record;
      if (given(o_report)) c.report = flags.report;
      if (given(o_stats)) c.stats = flags.stats;
      if (given(o_seed)) c.op.seed = flags.op.seed;
      if (given(o_op_speed)) c.op.speed_mm_s = flags.op.speed_mm_s;
      if (!given(o_vf)) vf = c.vf ? "on" : "off";
      if (!given(o_region)) region.clear();
      if (no_rt) c.realtime = false;
    }
    if (vf != "on" && vf != "off") throw ConfigError("--vf: '" + vf + "' is not on or off");
    c.vf = vf == "on";
    if (no_rt) c.realtime = false;
    if (!region.empty()) {
      double r[4];
      if (std::sscanf(region.c_str(), "%lf,%lf,%lf,%lf", &r[0], &r[1], &r[2], &r[3]) != 4)
        throw ConfigError("--scan-region: expected x0,y0,x1,y1");
      c.scan_region_mm = {r[0], r[1], r[2], r[3]};
    }
    validate(c);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(c.log_level));
  return vfreg::robot::app::run(c);
}
