#pragma once
// dVRK PSM kinematics from the dVRK's own modified-DH table (share/kinematic/PSM.json, tool
// LARGE_NEEDLE_DRIVER_400006), origin at the remote centre of motion: forward kinematics, the
// geometric Jacobian, joint limits. Fixed sizes: real-time safe.

#include <array>
#include <string>

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Jacobian6 = Eigen::Matrix<double, 6, 6>;  // rows: linear (3), angular (3); base frame

struct DhJoint {
  double alpha, a, d, offset;  // modified DH (Craig): RotX(α)·TransX(a)·RotZ(θ)·TransZ(d)
  bool prismatic;
  double lower, upper;  // limits, rad or m
};

struct PsmKinematics {
  std::array<DhJoint, 6> joints;
  Pose tool_tip;                 // from the last DH frame to the tip (the table's tooltip offset)
  Pose base = Pose::Identity();  // T_base_rcm

  std::string tool = "LARGE_NEEDLE_DRIVER_400006";  // the dVRK's name of the instrument

  static PsmKinematics large_needle_driver();
  // The dVRK's share/tool definitions: LARGE_NEEDLE_DRIVER_400006, PROGRASP_FORCEPS_400093
  // (also by their names without the part number). Throws std::invalid_argument for another.
  static PsmKinematics for_tool(const std::string& name);
  static const char* known_tools();  // for messages and --help

  // T_base_tip for q (6 joints).
  Pose forward(const Vec6& q) const;
  // J_base_tip: [v; ω] = J·q̇, the tip's linear velocity and angular velocity in the base frame.
  // The same chain gives the tip pose: pass T_base_tip to have it too, without a second pass.
  Jacobian6 jacobian(const Vec6& q, Pose* T_base_tip = nullptr) const;
  Vec6 lower() const;
  Vec6 upper() const;
  bool within_limits(const Vec6& q, double margin = 0.0) const;
};

}  // namespace vfreg::robot
