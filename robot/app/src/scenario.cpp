#include "scenario.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "backend.hpp"
#include "loop_output.hpp"
#include "process_options.hpp"
#include "robot_process.hpp"
#include "scenario_steps.hpp"
#include "server_link.hpp"
#include "stats_report.hpp"
#include "tissue.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/robot/rt/cycle_guard.hpp"
#include "vfreg/robot/rt/process_setup.hpp"
#include "vfreg/robot/safety/stop_signals.hpp"

namespace vfreg::robot::app {

using nlohmann::json;

namespace {

int say(const char* what, int code) {
  std::fprintf(stderr, "vfreg-robot: %s\n", what);
  return code;
}

// The devices of a hardware backend, ready and checked, into the process's options; 0, or the
// exit code (4: not ready in time, or not the instrument --psm-tool names).
int bring_up(const RobotConfig& c, Backend& backend, ProcessOptions& po) {
  if (!backend.hardware()) return 0;
  backend.start();
  std::string why;
  if (!backend.wait_ready(c.ready_timeout_s, &why)) {
    std::fprintf(stderr, "vfreg-robot: not ready after %.0f s: %s\n", c.ready_timeout_s,
                 why.c_str());
    return 4;
  }
  if (const std::string wrong = backend.instrument_mismatch(); !wrong.empty())
    return say(wrong.c_str(), 4);
  spdlog::info("devices ready");
  po.master = backend.master();
  po.slave = backend.slave();
  po.sensor = backend.sensor();
  po.psm_kinematics = backend.psm_kinematics();
  po.sensor_on_tool = !c.ati.empty() && c.ati_mount == "tool";
  return 0;
}

}  // namespace

int run(const RobotConfig& c) {
  Tissue tissue;
  try {
    tissue = load_tissue(c.phantom, c.true_curve);
    if ((c.scenario == "trace" || c.scenario == "full") && tissue.curve_mm.rows() < 2)
      throw InputError("--scenario " + c.scenario + " needs the true curve (--true-curve)");
  } catch (const InputError& e) {
    return say(e.what(), 3);
  }
  const rt::ProcessGrants pg = c.realtime ? rt::prepare_process() : rt::ProcessGrants{};
  const Placement placement =
      place(tissue, c.placement_mm, c.placement_yaw_deg, ContactOptions{}.probe_radius_m);
  ProcessOptions po;
  try {
    po = process_options(c, tissue, placement);
  } catch (const InputError& e) {
    return say(e.what(), 3);
  } catch (const std::exception& e) {
    return say(e.what(), 2);
  }
  const geometry::MeshClosestPoint truth(po.tissue_task_m);
  const geometry::Points curve_task =
      tissue.curve_mm.rows() ? placement.to_task(tissue.curve_mm) : geometry::Points();

  std::unique_ptr<Backend> backend;
  try {
    backend = std::make_unique<Backend>(c);
  } catch (const std::exception& e) {  // a bad address, a port taken, a bad calibration file
    return say(e.what(), 2);
  }
  if (const int code = bring_up(c, *backend, po)) return code;

  std::unique_ptr<RobotProcess> robot;
  std::unique_ptr<ServerLink> link;
  std::unique_ptr<LoopOutput> out;
  try {
    out = std::make_unique<LoopOutput>(c.record);
    robot = std::make_unique<RobotProcess>(std::move(po));
    if (!c.server.empty()) {
      link = std::make_unique<ServerLink>(c, robot->fixtures(), placement);
      if (!link->wait_healthy(10.0)) {
        std::fprintf(stderr, "vfreg-robot: --server %s: not reachable or not serving\n",
                     c.server.c_str());
        return 5;
      }
    }
  } catch (const ConfigError& e) {
    return say(e.what(), 2);
  } catch (const std::exception& e) {
    return say(e.what(), 3);
  }
  if (c.model.empty() && curve_task.rows() >= 2) {  // no server: the true geometry is the fixture
    const std::string bad = FixtureGeometry::check(tissue.mesh_mm, tissue.curve_mm, {});
    if (!bad.empty()) return say(("--true-curve: " + bad).c_str(), 3);
    robot->fixtures().publish(
        FixtureGeometry::build(0, tissue.mesh_mm, tissue.curve_mm, {}, placement));
  }
  const CycleCountsBefore before{rt::cycle_counts().allocations, rt::cycle_counts().locks};
  install_stop_signals();
  install_terminate_handler(&robot->fault());
  robot->start();
  if (link) link->start();
  robot->advance(0.050);
  spdlog::info("vfreg-robot: {} slave, scenario {}, {} clock; mlockall {}, heap {}; {}", c.slave,
               c.scenario, c.clock,
               pg.mlockall
                   ? "granted"
                   : ("refused" + (pg.mlock_error.empty() ? "" : " (" + pg.mlock_error + ")")),
               pg.heap_prefaulted ? "pre-faulted" : "not pre-faulted", robot->grants());

  json report;
  Scene scene{c, *robot, *backend, link.get(), placement, truth, curve_task, *out, report};
  bool ok = true;
  std::string failure;  // an exception that ended the scenario
  // The server's fixture first (the a-priori model while it has no version): with loop time
  // standing still on the simulated clock, every scenario starts on it at loop time 0.05 s.
  if (link) {
    scene.await_external(c.duration_s,
                         [&] { return link->latest_version() >= 0 || !link->gave_up().empty(); });
    if (link->latest_version() < 0 && stop_signal() == 0) {
      ok = false;
      report["error"] =
          "--server " + c.server + ": no fixture (" +
          (link->gave_up().empty() ? std::string("none within --duration-s") : link->gave_up()) +
          ")";
    }
  }
  try {
    if (!ok || stop_signal() != 0) {
      // nothing to run: no fixture, or a signal while it was awaited
    } else if (c.scenario == "explore") {
      explore(scene);
    } else if (c.scenario == "trace") {
      trace(scene);
    } else if (c.scenario == "full") {
      ok = full(scene);
    } else {
      hold(scene);
    }
  } catch (const std::exception& e) {
    failure = e.what();
    robot->fault().trip(rt::FaultReason::exception, robot->now_ns());
    spdlog::error("scenario {}: {}", c.scenario, failure);
  }
  // Every way out from here: the supervisor's safe stop, then the outputs.
  const StopReason why = !failure.empty()     ? StopReason::exception
                         : stop_signal() != 0 ? StopReason::signal
                         : scene.faulted()    ? StopReason::fault
                                              : StopReason::end;
  const SafeStopReport stopped = robot->safe_stop(why);  // the devices first, then the link
  if (link) link->stop();
  backend->stop();
  out->drain(*robot);
  spdlog::info("safe stop ({}): {} in {:.3f} s", to_string(why),
               stopped.confirmed ? "devices holding" : "NOT confirmed by every device",
               stopped.seconds_to_safe);

  // 6 on a FAULT; a clean signal is 0 whatever the scenario had left to do.
  const int code = robot->fault().tripped() ? 6 : (ok || why == StopReason::signal ? 0 : 1);
  try {
    if (!c.out_scan.empty()) geometry::write_point_set(c.out_scan, scene.scan_set());
    out->close();
    if (!c.stats.empty())
      write_json(c.stats, stats_json(*robot, *backend, link.get(), stopped, before, pg));
    report["scenario"] = c.scenario;
    report["slave"] = c.slave;
    report["backend"] = c.backend;
    report["loop_time_s"] = robot->loop_time();
    report["fault"] = robot->fault().tripped() ? rt::to_string(robot->fault().reason()) : "none";
    report["safe_stop"] = safe_stop_json(stopped);
    report["fixture"] = fixture_json(*robot, link.get());
    if (!failure.empty()) report["error"] = failure;
    if (!c.report.empty()) write_json(c.report, report);
  } catch (const std::exception& e) {
    return say(e.what(), 3);
  }
  std::printf("%s\n", report.dump(2).c_str());
  if (code == 6)
    std::fprintf(stderr, "vfreg-robot: ended in FAULT (%s)\n",
                 rt::to_string(robot->fault().reason()));
  return code;
}

}  // namespace vfreg::robot::app
