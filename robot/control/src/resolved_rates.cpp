#include "vfreg/robot/control/resolved_rates.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace vfreg::robot {

ResolvedRateResult resolved_rates(const PsmKinematics& k, const Vec6& q, const Twist& twist,
                                  double dt, const ResolvedRateOptions& o) {
  ResolvedRateResult r;
  if (!q.allFinite() || !twist.linear.allFinite() || !twist.angular.allFinite() || !(dt > 0.0))
    return r;
  Jacobian6 J = k.jacobian(q);
  Vec6 x_dot;
  x_dot << twist.linear, twist.angular * o.orientation_weight;
  J.bottomRows<3>() *= o.orientation_weight;
  if (o.position_only) {
    J.bottomRows<3>().setZero();
    x_dot.tail<3>().setZero();
  }
  const Vec6 lo = k.lower(), hi = k.upper();
  Eigen::Matrix<double, 6, 1> active = Vec6::Ones();  // 0: locked at a limit
  for (int pass = 0; pass < 6; ++pass) {
    Jacobian6 Ja = J;
    for (int i = 0; i < 6; ++i) Ja.col(i) *= active[i];
    // Damped least squares: q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ẋ, λ growing as σ_min falls under the threshold
    // (Nakamura & Hanafusa). In position-only mode the angular rows are zero: σ over the linear 3.
    const Eigen::JacobiSVD<Jacobian6> svd(Ja);
    const auto& sv = svd.singularValues();
    const int rank = o.position_only ? 3 : 6;
    const double s_min = sv[rank - 1];
    const double ratio = s_min < o.singular_threshold ? 1.0 - s_min / o.singular_threshold : 0.0;
    r.damping = o.max_damping * ratio;
    const double l2 = r.damping * r.damping;
    const Mat6 A = Ja * Ja.transpose() + Mat6::Identity() * (l2 > 0.0 ? l2 : 1e-12);
    r.q_dot = Ja.transpose() * A.ldlt().solve(x_dot);
    // Lock a joint that this step would carry past its limit (with margin), and solve again.
    bool changed = false;
    for (int i = 0; i < 6; ++i) {
      if (active[i] == 0.0) continue;
      const double next = q[i] + r.q_dot[i] * dt;
      if ((next > hi[i] - o.limit_margin && r.q_dot[i] > 0.0) ||
          (next < lo[i] + o.limit_margin && r.q_dot[i] < 0.0)) {
        active[i] = 0.0;
        changed = true;
      }
    }
    if (!changed) break;
  }
  r.locked_joints = 6 - static_cast<int>(active.sum());
  // Scale the whole motion (not each joint) to the velocity limits: the direction is kept.
  double scale = 1.0;
  for (int i = 0; i < 6; ++i) {
    r.q_dot[i] *= active[i];
    const double m = std::abs(r.q_dot[i]);
    if (m > o.max_joint_velocity[i]) scale = std::min(scale, o.max_joint_velocity[i] / m);
  }
  r.q_dot *= scale;
  r.scale = scale;
  return r;
}

}  // namespace vfreg::robot
