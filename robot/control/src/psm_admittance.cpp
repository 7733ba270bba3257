#include "vfreg/robot/control/psm_admittance.hpp"

#include "vfreg/robot/control/projection.hpp"

namespace vfreg::robot {

Twist psm_admittance(const PsmAdmittanceInput& in, const PsmAdmittanceOptions& o) {
  Twist out;
  const HybridCommand& c = in.command;
  const Vec3 x = in.T_base_tip.translation();
  if (!c.x_des.allFinite() || !c.x_dot_ff.allFinite() || !c.n.allFinite() || !x.allFinite() ||
      !in.f_sensed.allFinite())
    return out;                                                             // zero velocity: hold
  const Vec3 x_dot_des = o.position_gain_1_s * (c.x_des - x) + c.x_dot_ff;  // resolved rates
  Vec3 x_dot = x_dot_des;
  if (c.n.squaredNorm() > 0.0) {
    const Vec3 n = c.n.normalized();
    const double error = c.force_N - n.dot(in.f_sensed);  // > 0: pressing too lightly
    const Vec3 x_dot_adm = -o.admittance_m_s_N * error * n;
    x_dot = motion_projection(n) * x_dot_des + force_projection(n) * x_dot_adm;  // Fig. 4
  }
  const double speed = x_dot.norm();
  if (speed > o.max_speed_m_s) x_dot *= o.max_speed_m_s / speed;
  out.linear = x_dot;
  if (in.hold_orientation) {
    const Eigen::AngleAxisd e(in.R_des * in.T_base_tip.linear().transpose());
    out.angular = o.orientation_gain_1_s * e.angle() * e.axis();
  }
  return out;
}

}  // namespace vfreg::robot
