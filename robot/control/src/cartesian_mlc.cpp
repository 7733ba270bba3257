#include "vfreg/robot/control/cartesian_mlc.hpp"

#include <algorithm>

#include "vfreg/robot/control/projection.hpp"

namespace vfreg::robot {

CartesianMlcOutput CartesianMlc::update(const HybridCommand& c, const Vec3& x, const Vec3& f_sensed,
                                        bool in_contact, double dt) {
  CartesianMlcOutput out;
  if (!c.x_des.allFinite() || !c.x_dot_ff.allFinite() || !c.n.allFinite() || !x.allFinite() ||
      !f_sensed.allFinite() || !(dt > 0.0))
    return out;
  Vec3 x_dot = o_.position_gain_1_s * (c.x_des - x) + c.x_dot_ff;  // ẋ_des
  if (c.n.squaredNorm() == 0.0) {
    integral_ = 0.0;
  } else {
    const Vec3 n = c.n.normalized();
    const double error = c.force_N - n.dot(f_sensed);
    if (in_contact) {
      integral_ = std::clamp(integral_ + o_.force_integral_1_s * error * dt, -o_.max_integral_N,
                             o_.max_integral_N);
    } else {
      integral_ = 0.0;
      x_dot += -o_.admittance_m_s_N * error * n;  // ẋ_adm: approach until contact
    }
    // Fig. 5: in contact, the motion command in the tangent space and the force along n
    // (pressing: −n); before contact, velocity only, the approach included.
    if (in_contact) {
      out.force = force_projection(n) * (-(c.force_N + integral_) * n);
      x_dot = motion_projection(n) * x_dot;
    }
  }
  const double speed = x_dot.norm();
  if (speed > o_.max_speed_m_s) x_dot *= o_.max_speed_m_s / speed;
  out.velocity = x_dot;
  return out;
}

}  // namespace vfreg::robot
