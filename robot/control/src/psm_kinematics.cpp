#include "vfreg/robot/control/psm_kinematics.hpp"

#include <stdexcept>

#include <cmath>

namespace vfreg::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose dh(const DhJoint& j, double q) {
  const double theta = j.prismatic ? 0.0 : q + j.offset;  // the table's θ is 0 for joint 3
  const double d = j.prismatic ? q + j.offset : j.d;
  Pose T = Pose::Identity();
  T.rotate(Eigen::AngleAxisd(j.alpha, Vec3::UnitX()));
  T.translate(Vec3(j.a, 0.0, 0.0));
  T.rotate(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  T.translate(Vec3(0.0, 0.0, d));
  return T;
}

}  // namespace

PsmKinematics PsmKinematics::large_needle_driver() {
  PsmKinematics k;
  // REFERENCE.md, PSM table: α, a, d, offset, type, limits.
  k.joints = {{{kPi / 2, 0.0, 0.0, kPi / 2, false, -1.588, 1.588},
               {-kPi / 2, 0.0, 0.0, -kPi / 2, false, -0.925, 0.925},
               {kPi / 2, 0.0, 0.0, -0.4318, true, 0.0, 0.24},
               {0.0, 0.0, 0.4162, 0.0, false, -4.538, 4.538},
               {-kPi / 2, 0.0, 0.0, -kPi / 2, false, -1.396, 1.396},
               {-kPi / 2, 0.0091, 0.0, -kPi / 2, false, -1.396, 1.396}}};
  Eigen::Matrix4d tip;
  tip << 0, -1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0, 0, 1;
  k.tool_tip.matrix() = tip;
  return k;
}

// sawIntuitiveResearchKit share/tool/PROGRASP_FORCEPS_400093.json: the large needle driver's
// joints but for the wrist yaw's link length (a = 0.0107 m), the same tool tip offset.
PsmKinematics PsmKinematics::for_tool(const std::string& name) {
  PsmKinematics k = large_needle_driver();
  if (name == "LARGE_NEEDLE_DRIVER_400006" || name == "LARGE_NEEDLE_DRIVER") return k;
  if (name == "PROGRASP_FORCEPS_400093" || name == "PROGRASP_FORCEPS") {
    k.joints[5].a = 0.0107;
    k.tool = "PROGRASP_FORCEPS_400093";
    return k;
  }
  throw std::invalid_argument("unknown PSM tool '" + name + "' (known: " + known_tools() + ")");
}

const char* PsmKinematics::known_tools() {
  return "LARGE_NEEDLE_DRIVER_400006, PROGRASP_FORCEPS_400093";
}

Pose PsmKinematics::forward(const Vec6& q) const {
  Pose T = base;
  for (int i = 0; i < 6; ++i) T = T * dh(joints[i], q[i]);
  return T * tool_tip;
}

Jacobian6 PsmKinematics::jacobian(const Vec6& q, Pose* T_base_tip) const {
  // Joint i moves along / about the Z axis of its own DH frame (modified DH: frame i sits at
  // joint i, after RotX·TransX of the link before it).
  std::array<Pose, 6> frames;
  Pose T = base;
  for (int i = 0; i < 6; ++i) {
    T = T * dh(joints[i], q[i]);
    frames[i] = T;
  }
  const Pose tip = T * tool_tip;
  if (T_base_tip) *T_base_tip = tip;
  const Vec3 p_tip = tip.translation();
  Jacobian6 J;
  for (int i = 0; i < 6; ++i) {
    const Vec3 z = frames[i].linear().col(2);
    if (joints[i].prismatic) {
      J.col(i) << z, Vec3::Zero();
    } else {
      J.col(i) << z.cross(p_tip - frames[i].translation()), z;
    }
  }
  return J;
}

Vec6 PsmKinematics::lower() const {
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = joints[i].lower;
  return v;
}

Vec6 PsmKinematics::upper() const {
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = joints[i].upper;
  return v;
}

bool PsmKinematics::within_limits(const Vec6& q, double margin) const {
  for (int i = 0; i < 6; ++i)
    if (!(q[i] >= joints[i].lower + margin && q[i] <= joints[i].upper - margin)) return false;
  return true;
}

}  // namespace vfreg::robot
