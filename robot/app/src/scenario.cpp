#include "scenario.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "backend.hpp"
#include "console.hpp"
#include "metrics.hpp"
#include "recording.hpp"
#include "robot_process.hpp"
#include "scan_region.hpp"
#include "server_link.hpp"
#include "tissue.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/phantom/phantom.hpp"
#include "vfreg/robot/rt/cycle_guard.hpp"
#include "vfreg/robot/rt/process_setup.hpp"
#include "vfreg/robot/safety/stop_signals.hpp"

namespace vfreg::robot::app {

using nlohmann::json;

namespace {


// The raster's waypoints (Fig. 12a) in the tissue's frame, mm, at the height of its top.
void write_plan(const std::string& path, const RasterPlan& plan, const Placement& p,
                const Tissue& t) {
  const double top = p.to_task(t.mesh_mm.vertices).col(2).maxCoeff();
  geometry::Points task(plan.P_xy.rows(), 3);
  task.leftCols(2) = plan.P_xy;
  task.col(2).setConstant(top);
  try {
    geometry::write_curve(path, p.to_file(task));
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}

RasterPlan plan_scan(const Tissue& t, const Placement& p, const RobotConfig& c) {
  geometry::Points refs;
  if (c.scan_region_mm[2] > c.scan_region_mm[0]) {
    const double x0 = c.scan_region_mm[0], y0 = c.scan_region_mm[1], x1 = c.scan_region_mm[2],
                 y1 = c.scan_region_mm[3];
    const double z = t.mesh_mm.vertices.col(2).maxCoeff();
    refs.resize(4, 3);
    refs << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
  } else {  // default: the tissue's footprint less the margin
    refs = footprint_inside(t.mesh_mm, c.scan_margin_mm);
    if (refs.rows() < 3) throw ConfigError("scan_margin: leaves no region to scan");
  }
  RasterOptions ro;
  ro.line_spacing_m = c.scan_spacing_mm * 1e-3;
  ro.speed_m_s = c.scan_speed_mm_s * 1e-3;
  RasterPlan plan = plan_raster(p.to_task(refs), ro);
  spdlog::info("scan plan: {} lines, {:.0f} mm at {} mm/s ({:.0f} s)", (plan.P_xy.rows() - 1) / 2,
               plan.duration() * ro.speed_m_s * 1e3, c.scan_speed_mm_s, plan.duration());
  if (!c.out_plan.empty()) write_plan(c.out_plan, plan, p, t);
  return plan;
}

// The non-empty bins of a duration histogram, for plots: lower edges (µs) and counts.
json histogram_json(const rt::DurationHistogram& h) {
  json edges = json::array(), counts = json::array();
  for (int i = 0; i < rt::DurationHistogram::kBins; ++i) {
    if (const std::uint64_t n = h.bin(i)) {
      edges.push_back(rt::DurationHistogram::lower_edge_us(i));
      counts.push_back(n);
    }
  }
  return {{"lower_edge_us", edges}, {"count", counts}};
}

json loop_json(const rt::LoopStats& s) {
  const rt::Percentiles l = s.lateness.percentiles(), k = s.compute.percentiles();
  return {{"name", s.name},
          {"rate_hz", s.rate_hz},
          {"cycles", s.cycles.load()},
          {"overruns", s.overruns.load()},
          {"lateness_us", {{"p50", l.p50}, {"p99", l.p99}, {"p999", l.p999}, {"max", l.max}}},
          {"compute_us", {{"p50", k.p50}, {"p99", k.p99}, {"p999", k.p999}, {"max", k.max}}},
          {"lateness_histogram", histogram_json(s.lateness)}};
}

// `fault` of --stats: the latched reason, when (s of loop time) and which loop or device saw it.
json fault_json(RobotProcess& robot) {
  const rt::FaultLatch& f = robot.fault();
  if (!f.tripped()) return {{"reason", "none"}, {"at_s", nullptr}};
  return {{"reason", rt::to_string(f.reason())},
          {"at_s", static_cast<double>(f.time_ns() - robot.started_ns()) * 1e-9},
          {"source", f.source()}};
}

json safe_stop_json(const SafeStopReport& r) {
  return {{"reason", to_string(r.reason)},
          {"seconds_to_safe", r.seconds_to_safe},
          {"confirmed", r.confirmed},
          {"master_holding", r.master_holding},
          {"slave_holding", r.slave_holding}};
}

Mat3 registration(const RobotConfig& c) {  // roll, pitch, yaw (deg) about x, y, z: z·y·x
  const double d = M_PI / 180.0;
  return (Eigen::AngleAxisd(c.registration_rpy_deg[2] * d, Vec3::UnitZ()) *
          Eigen::AngleAxisd(c.registration_rpy_deg[1] * d, Vec3::UnitY()) *
          Eigen::AngleAxisd(c.registration_rpy_deg[0] * d, Vec3::UnitX()))
      .toRotationMatrix();
}

void write_json(const std::string& path, const json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": cannot write");
}

// Sleeps in small steps while draining the loops' output, until `done`, the time cap or a
// signal's request to stop.
template <class Done>
void run_until(RobotProcess& robot, double cap_s, std::vector<ContactSample>& contacts,
               std::vector<RecordSample>& records, Done&& done) {
  while (true) {
    robot.drain(&contacts, &records);
    if (stop_signal() != 0 || done() || (cap_s > 0.0 && robot.loop_time() >= cap_s)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}


// The probe centre's path over the true curve: lifted one probe radius along the tissue normal.
geometry::Points probe_path(const geometry::Points& curve_task, const geometry::MeshClosestPoint& s,
                            double r) {
  geometry::Points p = curve_task;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const geometry::MeshPoint m = s.closest(curve_task.row(i).transpose());
    p.row(i) += (m.normal * r).transpose();
  }
  return p;
}

OperatorOptions operator_options(const RobotConfig& c) {
  OperatorOptions o;
  // The operator's lengths are the master's, in mm; the speed is the slave's (mapped by the scale).
  o.speed_m_s = c.op.speed_mm_s * 1e-3 / c.scale;
  o.lag_s = c.op.lag_s;
  o.tremor_m = c.op.tremor_mm * 1e-3;
  o.wander_m = c.op.wander_mm * 1e-3;
  o.wander_tau_s = c.op.wander_tau_s;
  o.slowdown_m = c.op.slowdown_mm * 1e-3;
  o.seed = c.op.seed;
  return o;
}

}  // namespace

int run(const RobotConfig& c) {
  Tissue tissue;
  try {
    tissue = load_tissue(c.phantom, c.true_curve);
    if ((c.scenario == "trace" || c.scenario == "full") && tissue.curve_mm.rows() < 2)
      throw InputError("--scenario " + c.scenario + " needs the true curve (--true-curve)");
  } catch (const InputError& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 3;
  }
  const rt::ProcessGrants pg = c.realtime ? rt::prepare_process() : rt::ProcessGrants{};

  ProcessOptions po;
  po.psm = c.slave == "psm";
  po.realtime = c.realtime;
  po.rt_cpu = c.rt_cpu;
  po.stale_cycles = c.stale_cycles;
  po.contact.stiffness_N_m = c.tissue_stiffness_N_m;
  const Placement placement = place(tissue, c.placement_mm, c.placement_yaw_deg, po.contact.probe_radius_m);
  po.tissue_task_m = tissue.mesh_mm;
  po.tissue_task_m.vertices = placement.to_task(tissue.mesh_mm.vertices);
  po.tissue_top_z_m = po.tissue_task_m.vertices.col(2).maxCoeff();
  po.teleop.scale = c.scale;
  po.teleop.R_task_master = registration(c);
  po.psm_kinematics = psm_tool(c);
  po.safety.force_limit_N = c.force_limit_N;
  po.safety.master_force_limit_N = c.master_force_limit_N;
  po.safe_stop.timeout_s = c.safe_stop_timeout_s;
  po.teleop.force_N = c.force_N;
  po.teleop.render_vf = c.vf;
  po.teleop.fixture.probe_radius_m = po.contact.probe_radius_m;
  po.scan.force_N = c.force_N;
  po.scan.stiffness_N_m = c.stiffness_N_m;
  po.scan.floor_z_m = po.tissue_task_m.vertices.col(2).minCoeff() - 0.003;
  try {
    if (c.scenario == "explore" || c.scenario == "full") po.plan = plan_scan(tissue, placement, c);
  } catch (const InputError& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 2;
  }
  const geometry::MeshClosestPoint truth(po.tissue_task_m);
  const Mat3 po_R = po.teleop.R_task_master;
  const geometry::Points curve_task =
      tissue.curve_mm.rows() ? placement.to_task(tissue.curve_mm) : geometry::Points();

  std::unique_ptr<Backend> backend;
  try {
    backend = std::make_unique<Backend>(c);
  } catch (const std::exception& e) {  // a bad address, a port taken, a bad calibration file
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 2;
  }
  if (backend->hardware()) {
    backend->start();
    std::string why;
    if (!backend->wait_ready(c.ready_timeout_s, &why)) {
      std::fprintf(stderr, "vfreg-robot: not ready after %.0f s: %s\n", c.ready_timeout_s, why.c_str());
      return 4;
    }
    if (const std::string wrong = backend->instrument_mismatch(); !wrong.empty()) {
      std::fprintf(stderr, "vfreg-robot: %s\n", wrong.c_str());
      return 4;
    }
    spdlog::info("devices ready");
    po.master = backend->master();
    po.slave = backend->slave();
    po.sensor = backend->sensor();
    po.psm_kinematics = backend->psm_kinematics();
    po.sensor_on_tool = !c.ati.empty() && c.ati_mount == "tool";
  }

  std::unique_ptr<RobotProcess> robot;
  std::unique_ptr<ServerLink> link;
  try {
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
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 3;
  }
  if (c.model.empty() && curve_task.rows() >= 2) {  // no server: the true geometry is the fixture
    robot->fixtures().publish(FixtureGeometry::build(0, tissue.mesh_mm, tissue.curve_mm, {}, placement));
  }
  const std::uint64_t hooks_before = rt::cycle_counts().allocations;
  const std::uint64_t locks_before = rt::cycle_counts().locks;
  install_stop_signals();
  install_terminate_handler(&robot->fault());
  robot->start();
  if (link) link->start();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  spdlog::info("vfreg-robot: {} slave, scenario {}; mlockall {}, heap {}; {}", c.slave, c.scenario,
               pg.mlockall ? "granted" : ("refused" + (pg.mlock_error.empty() ? "" : " (" + pg.mlock_error + ")")),
               pg.heap_prefaulted ? "pre-faulted" : "not pre-faulted", robot->grants());

  std::vector<ContactSample> contacts;
  std::vector<RecordSample> records;
  json report;
  const double cap = c.duration_s;
  auto faulted = [&] { return robot->fault().tripped(); };
  bool ok = true;
  auto explore = [&] {
    robot->send({Command::Kind::behavior, Behavior::scan, Vec3::Zero()});
    run_until(*robot, cap, contacts, records, [&] { return faulted() || robot->status().scan_phase == ScanPhase::done; });
    const TeleOpStatus st = robot->status();
    if (st.scan_missed_tissue)
      spdlog::error("explore: no tissue under the scan's start (the approach reached the floor); "
                    "check --scan-region and the placement");
    std::vector<double> forces;
    double sq = 0.0;
    for (const ContactSample& s : contacts) {
      forces.push_back(s.force_N);
      const double d = truth.closest(s.point).distance;
      sq += d * d;
    }
    const MeanSd f = mean_sd(forces);
    report["explore"] = {{"contacts", contacts.size()},
                         {"contact_force_mean_N", f.mean},
                         {"contact_force_sd_N", f.sd},
                         {"surface_rms_mm", contacts.empty() ? 0.0 : std::sqrt(sq / contacts.size()) * 1e3},
                         {"stiffness_N_m", st.stiffness_N_m},
                         {"stiffness_estimated", st.stiffness_estimated},
                         {"stiffness_fit_r2", st.stiffness_fit_r2},
                         {"completed", st.scan_phase == ScanPhase::done && !st.scan_missed_tissue},
                         {"missed_tissue", st.scan_missed_tissue}};
  };
  auto scan_set = [&] {  // the exploration set in the tissue's own frame, mm
    geometry::PointSet s;
    s.points.resize(static_cast<Eigen::Index>(contacts.size()), 3);
    s.normals.resize(s.points.rows(), 3);
    for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
      s.points.row(i) = placement.to_file(contacts[i].point).transpose();
      s.normals.row(i) = (placement.R.transpose() * contacts[i].normal).transpose();
    }
    return s;
  };
  auto trace = [&] {
    const geometry::Points path = probe_path(curve_task, truth, 0.003);
    // Go above the curve's start and press onto it, then hand over to the operator.
    const Vec3 start = path.row(0).transpose();
    robot->send({Command::Kind::hold_at, Behavior::hold, start + Vec3(0, 0, 0.003)});
    run_until(*robot, cap, contacts, records, [&] {
      return faulted() || (robot->status().slave_p - (start + Vec3(0, 0, 0.003))).norm() < 5e-4;
    });
    robot->send({Command::Kind::behavior, Behavior::vf, Vec3::Zero()});
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // settle onto the tissue
    robot->drain(&contacts, &records);
    const TeleOpStatus st = robot->status();
    geometry::Points master_path = path;
    const Vec3 m0 = Vec3::Zero(), s0 = st.slave_p;
    for (Eigen::Index i = 0; i < path.rows(); ++i)
      master_path.row(i) =
          (m0 + po_R.transpose() * (path.row(i).transpose() - s0) / c.scale).transpose();
    const double t0 = robot->loop_time();
    if (!backend->master()) {
      robot->start_operator(master_path, operator_options(c));
    } else {
      spdlog::info("trace: the master is real; trace the curve by hand");
    }
    // Until the slave is into the curve's end zone, or 2 s after the operator meant to be there.
    const CurveProjection along(path);
    const double end_zone = along.end_zone(c.trace_trim_mm * 1e-3);
    double finished_at = -1.0;
    run_until(*robot, cap, contacts, records, [&] {
      if (finished_at < 0.0 && robot->operator_finished()) finished_at = robot->loop_time();
      return faulted() || along.closest(robot->status().slave_p).arc_length >= end_zone ||
             (finished_at >= 0.0 && robot->loop_time() > finished_at + 2.0);
    });
    run_until(*robot, robot->loop_time() + 0.1, contacts, records, [] { return false; });
    const TraceMetrics m = trace_metrics(records, t0, along, c.trace_trim_mm * 1e-3);
    report["trace"] = {{"tracking_rms_mm", m.rms_mm},
                       {"completion_time_s", m.completed ? m.completion_time_s : -1.0},
                       {"completed", m.completed},
                       {"samples", m.samples},
                       {"vf", c.vf},
                       {"fixture_version", robot->status().fixture_version}};
    robot->send({Command::Kind::behavior, Behavior::hold, Vec3::Zero()});
  };

  std::string failure;  // an exception that ended the scenario
  try {
  if (c.scenario == "explore") {
    explore();
  } else if (c.scenario == "trace") {
    if (link) run_until(*robot, cap, contacts, records, [&] { return link->latest_version() >= 0; });
    trace();
  } else if (c.scenario == "full") {
    explore();
    const int before = link->latest_version();
    std::string update;
    if (!faulted() && !contacts.empty()) {
      link->upload(scan_set());
      // Keep the loops running (holding) while the server updates the fixture.
      const double give_up = robot->loop_time() + c.update_timeout_s;
      run_until(*robot, cap, contacts, records, [&] {
        return faulted() || link->upload_state() == ServerLink::Upload::failed ||
               (link->latest_version() > before && robot->status().fixture_version > before) ||
               robot->loop_time() > give_up;
      });
      const ServerLink::Upload u = link->upload_state();
      if (u == ServerLink::Upload::done || link->latest_version() > before) {
        update = "done";
      } else if (faulted() || stop_signal() != 0) {
        update = faulted() ? "interrupted (fault)" : "interrupted (signal)";
        ok = false;
      } else if (u == ServerLink::Upload::running || link->upload_timed_out()) {
        update = "timed out";  // the old fixture is not traced as if it were the new one
        spdlog::error("UpdateFixture: no new version within update_timeout ({} s)", c.update_timeout_s);
        ok = false;
      } else {
        update = "failed: " + link->upload_error();
        spdlog::error("UpdateFixture: {}", link->upload_error());
        ok = false;
      }
    } else {
      update = faulted() ? "not sent (fault)" : "not sent (no contacts)";
      ok = false;
    }
    if (ok && !faulted()) trace();
    report["full"] = {{"update", update},
                      {"fixture_versions_seen", link->versions_seen()},
                      {"update_seconds", link->update_seconds()},
                      {"uploaded_version", link->uploaded_version()},
                      {"watch_disconnects", link->disconnects()}};
  } else {  // hold
    robot->send({Command::Kind::behavior, Behavior::hold, Vec3::Zero()});
    const Vec3 p0 = robot->status().slave_p;
    if (c.console) {  // until `quit`, the end of stdin, or the cap
      LineReader stdin_lines(0);
      std::printf("vfreg-robot console: hold follow vf safe clutch present clear status quit\n");
      std::fflush(stdout);
      run_until(*robot, cap, contacts, records, [&] {
        while (const auto line = stdin_lines.next())
          if (!console_command(*robot, *line, std::cout, [&] { backend->relatch(); })) return true;
        return stdin_lines.ended();
      });
    } else {  // until the cap, or a fault
      run_until(*robot, cap > 0.0 ? cap : 5.0, contacts, records, faulted);
    }
    std::vector<double> fx, fy, fz;  // as the sensor gives it, in its frame
    for (const RecordSample& r : records)
      fx.push_back(r.sensor_force.x()), fy.push_back(r.sensor_force.y()), fz.push_back(r.sensor_force.z());
    const MeanSd x = mean_sd(fx), y = mean_sd(fy), z = mean_sd(fz);
    report["hold"] = {{"slave_drift_mm", (robot->status().slave_p - p0).norm() * 1e3},
                      {"force_mean_N", {x.mean, y.mean, z.mean}},
                      {"force_sd_N", {x.sd, y.sd, z.sd}}};
  }
  } catch (const std::exception& e) {
    failure = e.what();
    robot->fault().trip(rt::FaultReason::exception, rt::monotonic_ns());
    spdlog::error("scenario {}: {}", c.scenario, failure);
  }
  // Every way out from here: the supervisor's safe stop, then the outputs.
  const StopReason why = !failure.empty()       ? StopReason::exception
                         : stop_signal() != 0   ? StopReason::signal
                         : faulted()            ? StopReason::fault
                                                : StopReason::end;
  if (link) link->stop();
  const SafeStopReport stopped = robot->safe_stop(why);
  backend->stop();
  robot->drain(&contacts, &records);
  spdlog::info("safe stop ({}): {} in {:.3f} s", to_string(why),
               stopped.confirmed ? "devices holding" : "NOT confirmed by every device",
               stopped.seconds_to_safe);

  // Outputs, then the figures.
  const rt::CycleCounts counts = rt::cycle_counts();
  int code = robot->fault().tripped() ? 6 : (ok ? 0 : 1);
  try {
    if (!c.out_scan.empty()) {
      const geometry::PointSet s = scan_set();
      geometry::write_point_set(c.out_scan, s);
    }
    if (!c.record.empty()) write_recording(c.record, records);
    if (!c.stats.empty()) {
      json loops = json::array();
      for (const rt::LoopStats* l : robot->loops()) loops.push_back(loop_json(*l));
      json st = {{"loops", loops},
                 {"baseline", loop_json(robot->baseline())},
                 {"watchdog_trips", robot->fault().trips()},
                 {"fault", fault_json(*robot)},
                 {"safe_stop", safe_stop_json(stopped)},
                 {"behaviours_refused", robot->behaviours_refused()},
                 {"fixtures_refused", link ? link->fixtures_refused() : 0},
                 {"allocations_in_cycles", rt::hooks_installed() ? json(counts.allocations - hooks_before) : json(nullptr)},
                 {"locks_in_cycles", rt::hooks_installed() ? json(counts.locks - locks_before) : json(nullptr)},
                 {"fixture_swaps", robot->fixtures().swaps()},
                 {"dropped_samples", robot->dropped_samples()},
                 {"devices", backend->devices_json()},
                 {"granted", {{"mlockall", pg.mlockall}, {"threads", robot->grants()}}}};
      write_json(c.stats, st);
    }
    report["scenario"] = c.scenario;
    report["slave"] = c.slave;
    report["backend"] = c.backend;
    report["loop_time_s"] = robot->loop_time();
    report["fault"] = robot->fault().tripped() ? rt::to_string(robot->fault().reason()) : "none";
    report["safe_stop"] = safe_stop_json(stopped);
    if (!failure.empty()) report["error"] = failure;
    if (!c.report.empty()) write_json(c.report, report);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfreg-robot: %s\n", e.what());
    return 3;
  }
  std::printf("%s\n", report.dump(2).c_str());
  if (code == 6) std::fprintf(stderr, "vfreg-robot: ended in FAULT (%s)\n", rt::to_string(robot->fault().reason()));
  return code;
}

}  // namespace vfreg::robot::app
