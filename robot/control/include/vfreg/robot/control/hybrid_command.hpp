#pragma once
// What TeleOp (or the scan planner) asks of a slave MLC: a position to go to, a feed-forward
// velocity, and a contact force to hold along a direction (section 2.1, Figs. 4-5).

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

struct HybridCommand {
  Vec3 x_des = Vec3::Zero();     // m, base frame
  Vec3 x_dot_ff = Vec3::Zero();  // m/s, feed-forward along the path
  Vec3 n = Vec3::Zero();         // unit surface normal (out of the surface); zero: motion only
  double force_N = 0.0;          // contact force to hold: the probe presses along −n this hard
};

}  // namespace vfreg::robot
