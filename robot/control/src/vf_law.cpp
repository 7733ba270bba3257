#include "vfreg/robot/control/vf_law.hpp"

namespace vfreg::robot {

Vec3 vf_force(const ImpedanceSpec& s, const Vec3& p, const Vec3& p_dot) {
  if (!s.enabled) return Vec3::Zero();
  const Vec3 e = s.R_c.transpose() * (p - s.p_c);  // Algorithm 1, line 1: error in {C}
  const Vec3 v = s.R_c.transpose() * p_dot;        // line 3: velocity in {C}
  Vec3 g;
  for (int i = 0; i < 3; ++i) {  // lines 4-8: gains by the sign of e_i
    g[i] = e[i] > 0.0 ? s.a_pos[i] + s.k_pos[i] * e[i] + s.b_pos[i] * v[i]
                      : s.a_neg[i] + s.k_neg[i] * e[i] + s.b_neg[i] * v[i];
  }
  Vec3 tau = s.R_c * g;  // line 10: back to the base frame
  if (!tau.allFinite()) return Vec3::Zero();
  const double n = tau.norm();
  if (n > s.max_force_N) tau *= s.max_force_N / n;  // the supervisor's cap on the hand
  return tau;
}

}  // namespace vfreg::robot
