#pragma once
// The steps of vfreg-robot's scenarios, on a running robot process: explore (the force-controlled
// raster, Fig. 12), trace (section 5: the operator follows the curve with or without the VF),
// full (explore, upload, wait for the update while the loops hold, trace the new fixture) and
// hold (optionally with the console). Each leaves its figures in the report. Not real-time: they
// poll the loops' status and drain their output every 10 ms of loop time. On the simulated clock
// they drive the loops themselves (RobotProcess::advance), so a run depends on its inputs only.

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "backend.hpp"
#include "config.hpp"
#include "loop_output.hpp"
#include "robot_process.hpp"
#include "server_link.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/robot/safety/stop_signals.hpp"

namespace vfreg::robot::app {

struct Scene {
  const RobotConfig& c;
  RobotProcess& robot;
  Backend& backend;
  ServerLink* link;                        // null without --server
  const Placement& placement;
  const geometry::MeshClosestPoint& truth;  // the true tissue, task frame
  const geometry::Points& curve_task;       // the true curve, task frame (may be empty)
  LoopOutput& out;
  nlohmann::json& report;

  bool faulted() const { return robot.fault().tripped(); }
  // Drains the loops until `done`, the time cap (loop time, s; ≤ 0: none) or a stop signal.
  // Pace::person: a person is in the loop (the console); the simulated clock keeps to the wall's.
  enum class Pace : std::uint8_t { cpu, person };
  template <class Done>
  void run_until(double cap_s, Done&& done, Pace pace = Pace::cpu);
  // Waits for the world outside the loops (the server) until `done`, a stop signal or
  // `timeout_s` of wall time (≤ 0: none); false on the timeout. On the wall clock the loops run
  // on meanwhile; on the simulated clock loop time stands still, so the server's pace does not
  // enter the run (the loops see the new version at the same loop time whatever it took). A
  // version the watch brings while the loops run (nobody awaits it) lands at a loop time that
  // depends on the machine, on either clock.
  template <class Done>
  bool await_external(double timeout_s, Done&& done);
  // The contacts so far, task frame (m), thinned to about spacing_m (thin_contacts) where > 0.
  geometry::PointSet contact_set(double spacing_m = 0.0) const;
  // The same as the exploration set, in the tissue's own frame, mm (spacing in mm).
  geometry::PointSet scan_set(double spacing_mm = 0.0) const;
};

template <class Done>
void Scene::run_until(double cap_s, Done&& done, Pace pace) {
  while (true) {
    out.drain(robot);
    if (stop_signal() != 0 || done() || (cap_s > 0.0 && robot.loop_time() >= cap_s)) return;
    robot.advance(0.010);
    if (pace == Pace::person && robot.simulated()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

template <class Done>
bool Scene::await_external(double timeout_s, Done&& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    out.drain(robot);
    if (stop_signal() != 0 || done()) return true;
    if (timeout_s > 0.0 && std::chrono::steady_clock::now() >= until) return false;
    if (robot.simulated()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } else {
      robot.advance(0.010);
    }
  }
}

// The raster (Fig. 12a; with --batch-s, its contacts streamed as provisional batches meanwhile)
// or the adaptive exploration (adaptive_explore.hpp), by --explore; report["explore"] either way.
void explore(Scene& s);
// The first contact in each cube of side spacing_m (task frame), in the order recorded: an even
// density, so that where the probe went often does not outweigh the rest in the registration.
std::vector<const ContactSample*> thin_contacts(const std::vector<ContactSample>& contacts,
                                                double spacing_m);
// A provisional version's row of report["explore"]["provisional"]: its version, the exploration
// time and contacts it came at, its predicted error (p95 of the curve's confidence), fit check,
// and, with the true curve, its true ε_o (eq. 5).
nlohmann::json provisional_row(const Scene& s, const ServerLink::Provisional& p, double t0_s);
void trace(Scene& s);
bool full(Scene& s);  // false when the update did not come (the report says why)
void hold(Scene& s);

}  // namespace vfreg::robot::app
