#include "vfreg/robot/control/mtm_kinematics.hpp"

namespace vfreg::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose dh(const StandardDhJoint& j, double q) {
  Pose T = Pose::Identity();
  T.rotate(Eigen::AngleAxisd(q + j.offset, Vec3::UnitZ()));
  T.translate(Vec3(j.a, 0.0, j.d));  // TransZ(d)·TransX(a): both translations, before RotX(α)
  T.rotate(Eigen::AngleAxisd(j.alpha, Vec3::UnitX()));
  return T;
}

}  // namespace

MtmKinematics MtmKinematics::mtm_right() {
  MtmKinematics k;
  // REFERENCE.md, MTM (right) table: α, a, d, offset, limits.
  k.joints = {{{kPi / 2, 0.0, 0.0, -kPi / 2, -1.134, 0.698},
               {0.0, 0.2794, 0.0, -kPi / 2, -0.314, 1.134},
               {-kPi / 2, 0.3645, 0.0, kPi / 2, -0.873, 0.611},
               {kPi / 2, 0.0, 0.1506, 0.0, -1.658, 3.578},
               {-kPi / 2, 0.0, 0.0, 0.0, -1.658, 3.229},
               {kPi / 2, 0.0, 0.0, -kPi / 2, -0.785, 0.785},
               {0.0, 0.0, 0.0, kPi / 2, -8.378, 7.854}}};
  return k;
}

Pose MtmKinematics::forward(const Vec7& q) const {
  Pose T = Pose::Identity();
  for (int i = 0; i < 7; ++i) T = T * dh(joints[i], q[i]);
  return T;
}

Jacobian3x7 MtmKinematics::position_jacobian(const Vec7& q, Pose* T_base_tip) const {
  // Joint i turns about z of frame i−1 (standard DH): J_i = z_{i−1} × (p − o_{i−1}).
  std::array<Pose, 8> frames;
  frames[0] = Pose::Identity();
  for (int i = 0; i < 7; ++i) frames[i + 1] = frames[i] * dh(joints[i], q[i]);
  const Vec3 p = frames[7].translation();
  Jacobian3x7 J;
  for (int i = 0; i < 7; ++i) {
    const Vec3 z = frames[i].linear().col(2), o = frames[i].translation();
    J.col(i) = z.cross(p - o);
  }
  if (T_base_tip) *T_base_tip = frames[7];
  return J;
}

}  // namespace vfreg::robot
