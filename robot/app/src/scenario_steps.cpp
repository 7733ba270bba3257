#include "scenario_steps.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <thread>
#include <unordered_set>

#include "adaptive_explore.hpp"
#include "console.hpp"
#include "metrics.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/robot/planning/explore_stop.hpp"
#include "vfreg/robot/safety/stop_signals.hpp"

namespace vfreg::robot::app {
namespace {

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

constexpr double kReachStartS = 20.0;     // loop time for the slave to get above the curve's start
constexpr double kStartToleranceM = 0.003;  // and how close it must be then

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

std::vector<const ContactSample*> thin_contacts(const std::vector<ContactSample>& contacts,
                                                double spacing_m) {
  std::vector<const ContactSample*> kept;
  kept.reserve(contacts.size());
  std::unordered_set<std::uint64_t> cells;
  for (const ContactSample& k : contacts) {
    if (!(spacing_m > 0.0)) {
      kept.push_back(&k);
      continue;
    }
    std::uint64_t key = 0;
    for (int i = 0; i < 3; ++i)
      key |= (static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(k.point[i] / spacing_m))) &
              0x1fffff)
             << (21 * i);
    if (cells.insert(key).second) kept.push_back(&k);
  }
  return kept;
}

geometry::PointSet Scene::contact_set(double spacing_m) const {
  const std::vector<const ContactSample*> kept = thin_contacts(out.contacts(), spacing_m);
  geometry::PointSet s;
  s.points.resize(static_cast<Eigen::Index>(kept.size()), 3);
  s.normals.resize(s.points.rows(), 3);
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    s.points.row(i) = kept[static_cast<std::size_t>(i)]->point.transpose();
    s.normals.row(i) = kept[static_cast<std::size_t>(i)]->normal.transpose();
  }
  return s;
}

geometry::PointSet Scene::scan_set(double spacing_mm) const {
  const geometry::PointSet task = contact_set(spacing_mm * 1e-3);
  return {placement.to_file(task.points), placement.normals_to_file(task.normals)};
}

namespace {

// ε_o of eq. 5: the RMS distance from the curve's samples to the true curve (task frame), mm.
double true_error_mm(const geometry::Points& curve, const geometry::Points& truth) {
  double sq = 0.0;
  for (Eigen::Index i = 0; i < curve.rows(); ++i) {
    const double d = geometry::closest_point_on_polyline(truth, curve.row(i).transpose()).distance;
    sq += d * d;
  }
  return curve.rows() ? std::sqrt(sq / static_cast<double>(curve.rows())) * 1e3 : 0.0;
}

// The raster; with --batch-s and a server, the contacts so far go up as a provisional batch
// every batch_s of loop time while it runs (one at a time: none while the last is under way).
void explore_raster(Scene& s) {
  const double t0 = s.robot.loop_time();
  const double every = s.link ? s.c.exploration.batch_s : 0.0;
  double next_batch = t0 + every;
  int batches = 0, last_version = -1;
  nlohmann::json versions = nlohmann::json::array();
  s.robot.send({Command::Kind::behavior, Behavior::scan, Vec3::Zero()});
  s.run_until(s.c.duration_s, [&] {
    if (every > 0.0) {
      const ServerLink::Provisional pv = s.link->provisional();
      if (pv.geometry && pv.geometry->version != last_version) {
        last_version = pv.geometry->version;
        versions.push_back(provisional_row(s, pv, t0));
      }
      if (s.robot.loop_time() >= next_batch &&
          s.link->upload_state() != ServerLink::Upload::running && s.out.contacts().size() >= 10) {
        s.link->upload(s.scan_set(), {.provisional = true});
        ++batches;
        next_batch = s.robot.loop_time() + every;
      }
    }
    return s.faulted() || s.robot.status().scan_phase == ScanPhase::done;
  });
  const TeleOpStatus st = s.robot.status();
  if (st.scan_missed_tissue)
    spdlog::error(
        "explore: no tissue under the scan's start (the approach reached the floor); "
        "check --scan-region and the placement");
  s.report["explore"] = {
      {"method", "raster"},
      {"seconds", s.robot.loop_time() - t0},
      {"scan_governor", s.c.governor.on},
      {"raster_s", st.scan_raster_s},  // the governor's cost: against plan_s at constant speed
      {"plan_s", s.robot.options().plan ? s.robot.options().plan->duration() : 0.0},
      {"completed", st.scan_phase == ScanPhase::done && !st.scan_missed_tissue},
      {"missed_tissue", st.scan_missed_tissue}};
  if (every > 0.0) {
    s.report["explore"]["batches"] = batches;
    s.report["explore"]["provisional"] = versions;
  }
}

}  // namespace

nlohmann::json provisional_row(const Scene& s, const ServerLink::Provisional& p, double t0_s) {
  const FixtureGeometry& g = *p.geometry;
  nlohmann::json row = {
      {"version", g.version},
      {"seconds", s.robot.loop_time() - t0_s},
      {"contacts", s.out.contacts().size()},
      {"predicted_error_mm", g.curve_error_m.size() ? predicted_error_mm(g.curve_error_m) : -1.0},
      {"fit_check", api::to_string(p.fit_check.verdict)}};
  if (s.curve_task.rows() >= 2) row["true_error_mm"] = true_error_mm(g.curve, s.curve_task);
  return row;
}

void explore(Scene& s) {
  if (s.c.exploration.method == "adaptive") {
    explore_adaptive(s);
  } else {
    explore_raster(s);
  }
  const TeleOpStatus st = s.robot.status();
  std::vector<double> forces;
  double sq = 0.0;
  for (const ContactSample& k : s.out.contacts()) {
    forces.push_back(k.force_N);
    const double d = s.truth.closest(k.point).distance;
    sq += d * d;
  }
  const std::size_t n = s.out.contacts().size();
  const MeanSd f = mean_sd(forces);
  nlohmann::json& e = s.report["explore"];
  e["contacts"] = n;
  e["contact_force_mean_N"] = f.mean;
  e["contact_force_sd_N"] = f.sd;
  e["surface_rms_mm"] = n == 0 ? 0.0 : std::sqrt(sq / static_cast<double>(n)) * 1e3;
  e["stiffness_N_m"] = st.stiffness_N_m;
  e["stiffness_estimated"] = st.stiffness_estimated;
  e["stiffness_fit_r2"] = st.stiffness_fit_r2;
}

void trace(Scene& s) {
  const RobotConfig& c = s.c;
  RobotProcess& robot = s.robot;
  const double cap = c.duration_s;
  const geometry::Points path = probe_path(s.curve_task, s.truth, 0.003);
  // Go above the curve's start and press onto it, then hand over to the operator.
  const Vec3 above = path.row(0).transpose() + Vec3(0, 0, 0.003);
  robot.send({Command::Kind::hold_at, Behavior::hold, above});
  // Bounded: a start the slave cannot reach (its workspace, a joint limit) ends the trace here,
  // said so, instead of holding for ever on the simulated clock without --duration-s.
  const double reach_by = robot.loop_time() + kReachStartS;
  s.run_until(cap, [&] {
    return s.faulted() || (robot.status().slave_p - above).norm() < 5e-4 ||
           robot.loop_time() > reach_by;
  });
  // A PSM holding near its workspace's edge may settle a millimetre off: close enough to start.
  const double off_m = (robot.status().slave_p - above).norm();
  if (off_m >= 5e-4 && off_m < kStartToleranceM)
    spdlog::warn("trace: the slave settled {:.1f} mm from the curve's start; starting there",
                 off_m * 1e3);
  if (off_m >= kStartToleranceM) {
    spdlog::error("trace: the slave did not reach the curve's start within {} s ({:.1f} mm off)",
                  kReachStartS, off_m * 1e3);
    s.report["trace"] = {{"completed", false},
                         {"completion_time_s", -1.0},
                         {"vf", c.vf},
                         {"error", "the slave did not reach the curve's start"},
                         {"fixture_version", robot.status().fixture_version}};
    robot.send({Command::Kind::behavior, Behavior::hold, Vec3::Zero()});
    return;
  }
  robot.send({Command::Kind::behavior, Behavior::vf, Vec3::Zero()});
  s.run_until(robot.loop_time() + 0.3, [] { return false; });  // settle onto the tissue
  const TeleOpStatus st = robot.status();
  // The operator's path in the master's frame: back through the registration and the scale.
  const Mat3& R = robot.options().teleop.R_task_master;
  geometry::Points master_path = path;
  for (Eigen::Index i = 0; i < path.rows(); ++i)
    master_path.row(i) =
        (R.transpose() * (path.row(i).transpose() - st.slave_p) / c.scale).transpose();
  const double t0 = robot.loop_time();
  s.out.keep_records(true);  // the trace's metrics need its rows
  if (!s.backend.master()) {
    robot.start_operator(master_path, operator_options(c));
  } else {
    spdlog::info("trace: the master is real; trace the curve by hand");
  }
  // Until the slave is into the curve's end zone, or 2 s after the operator meant to be there.
  const CurveProjection along(path);
  const double end_zone = along.end_zone(c.trace_trim_mm * 1e-3);
  double finished_at = -1.0;
  s.run_until(cap, [&] {
    if (finished_at < 0.0 && robot.operator_finished()) finished_at = robot.loop_time();
    return s.faulted() || along.closest(robot.status().slave_p).arc_length >= end_zone ||
           (finished_at >= 0.0 && robot.loop_time() > finished_at + 2.0);
  });
  s.run_until(robot.loop_time() + 0.1, [] { return false; });
  const TraceMetrics m = trace_metrics(s.out.kept(), t0, along, c.trace_trim_mm * 1e-3);
  s.out.keep_records(false);
  s.report["trace"] = {{"tracking_rms_mm", m.rms_mm},
                       {"completion_time_s", m.completed ? m.completion_time_s : -1.0},
                       {"completed", m.completed},
                       {"samples", m.samples},
                       {"vf", c.vf},
                       {"fixture_version", robot.status().fixture_version}};
  robot.send({Command::Kind::behavior, Behavior::hold, Vec3::Zero()});
}

bool full(Scene& s) {
  ServerLink& link = *s.link;
  explore(s);
  std::string update;
  bool ok = false;
  if (stop_signal() != 0) {
    update = "not sent (signal)";
  } else if (!s.faulted() && !s.out.contacts().empty()) {
    // A raster's last batch may still be under way: upload() would wait for it on this thread.
    s.await_external(s.c.update_timeout_s, [&] {
      return s.faulted() || link.upload_state() != ServerLink::Upload::running;
    });
    // Adaptive touches cluster: their upload is thinned to an even density (--upload-spacing-mm).
    link.upload(s.scan_set(s.c.exploration.method == "adaptive" ? s.c.exploration.upload_spacing_mm
                                                                 : 0.0));
    // The loops hold while the server updates the fixture (on the wall clock they run on). The
    // update is the version UpdateFixture returns, not whatever the watch brings meanwhile.
    const double cap = s.c.duration_s;
    s.await_external(s.c.update_timeout_s, [&] {
      return s.faulted() || link.upload_state() == ServerLink::Upload::failed ||
             link.upload_state() == ServerLink::Upload::done ||
             (cap > 0.0 && s.robot.loop_time() >= cap);
    });
    const ServerLink::Upload u = link.upload_state();
    const int v = link.uploaded_version();
    // Done, neither suspect nor refused by the fixture check: published; TeleOp swaps it in at its
    // next cycle.
    const bool published = u == ServerLink::Upload::done && link.upload_accepted();
    if (published)
      s.run_until(s.robot.loop_time() + 1.0,
                  [&] { return s.faulted() || s.robot.status().fixture_version >= v; });
    if (published && s.robot.status().fixture_version >= v) {
      update = "done";  // the new version is the one the loops render
      ok = true;
    } else if (u == ServerLink::Upload::done && link.upload_suspect()) {
      update = "suspect";  // the data do not pin it: not rendered, so not traced either
      spdlog::error("UpdateFixture: version {} is suspect; not traced; version {} stays in force",
                    v, s.robot.status().fixture_version);
    } else if (u == ServerLink::Upload::done && !published) {
      update = "refused (the new version failed the fixture check)";
      spdlog::error("UpdateFixture: version {} refused by the fixture check; not traced", v);
    } else if (s.faulted() || stop_signal() != 0) {
      update = s.faulted() ? "interrupted (fault)" : "interrupted (signal)";
    } else if (u == ServerLink::Upload::running || link.upload_timed_out()) {
      update = "timed out";  // the old fixture is not traced as if it were the new one
      spdlog::error("UpdateFixture: no new version within update_timeout ({} s)",
                    s.c.update_timeout_s);
    } else {
      update = "failed: " + link.upload_error();
      spdlog::error("UpdateFixture: {}", link.upload_error());
    }
  } else {
    update = s.faulted() ? "not sent (fault)" : "not sent (no contacts)";
  }
  if (ok && !s.faulted()) trace(s);
  s.report["full"] = {{"update", update},
                      {"fixture_versions_seen", link.versions_seen()},
                      {"update_seconds", link.update_seconds()},
                      {"uploaded_version", link.uploaded_version()},
                      {"watch_disconnects", link.disconnects()}};
  return ok;
}

void hold(Scene& s) {
  RobotProcess& robot = s.robot;
  const double cap = s.c.duration_s;
  robot.send({Command::Kind::behavior, Behavior::hold, Vec3::Zero()});
  const Vec3 p0 = robot.status().slave_p;
  if (s.c.console) {  // until `quit`, the end of stdin, or the cap; a fault holds the safe state
    LineReader stdin_lines(0);
    std::printf("vfreg-robot console: hold follow vf safe clutch present clear status quit\n");
    std::fflush(stdout);
    s.run_until(
        cap,
        [&] {
          while (const auto line = stdin_lines.next())
            if (!console_command(robot, *line, std::cout, [&] { s.backend.relatch(); }))
              return true;
          return stdin_lines.ended();
        },
        Scene::Pace::person);
  } else {  // until the cap, or a fault
    s.run_until(cap > 0.0 ? cap : 5.0, [&] { return s.faulted(); });
  }
  const std::array<MeanSd, 3> f = s.out.sensor_force();  // as the sensor gives it, in its frame
  s.report["hold"] = {{"slave_drift_mm", (robot.status().slave_p - p0).norm() * 1e3},
                      {"force_mean_N", {f[0].mean, f[1].mean, f[2].mean}},
                      {"force_sd_N", {f[0].sd, f[1].sd, f[2].sd}}};
}

}  // namespace vfreg::robot::app
