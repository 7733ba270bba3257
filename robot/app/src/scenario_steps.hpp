#pragma once
// The steps of vfreg-robot's scenarios, on a running robot process: explore (the force-controlled
// raster, Fig. 12), trace (section 5: the operator follows the curve with or without the VF),
// full (explore, upload, wait for the update while the loops hold, trace the new fixture) and
// hold (optionally with the console). Each leaves its figures in the report. Not real-time: they
// poll the loops' status and drain their output every 10 ms.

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
  template <class Done>
  void run_until(double cap_s, Done&& done);
  // The contacts so far as the exploration set, in the tissue's own frame, mm.
  geometry::PointSet scan_set() const;
};

template <class Done>
void Scene::run_until(double cap_s, Done&& done) {
  while (true) {
    out.drain(robot);
    if (stop_signal() != 0 || done() || (cap_s > 0.0 && robot.loop_time() >= cap_s)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void explore(Scene& s);
void trace(Scene& s);
bool full(Scene& s);  // false when the update did not come (the report says why)
void hold(Scene& s);

}  // namespace vfreg::robot::app
