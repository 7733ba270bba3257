#include "vfreg/robot/planning/wrist_optimizer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace vfreg::robot {
namespace {

// The exploration frame {E}: ẑ_e = n̂, x̂_e the motion on the tangent plane, ŷ_e = ẑ_e × x̂_e.
Vec3 y_e(const Vec3& n, const Vec3& motion) {
  Vec3 x = motion - motion.dot(n) * n;
  if (x.squaredNorm() < 1e-16) x = n.unitOrthogonal();
  return n.cross(x.normalized());
}

}  // namespace

WristResult wrist_objective(const Mat3& R, const Vec3& normal, const Vec3& motion) {
  WristResult r;
  const Vec3 n = normal.normalized();
  const Vec3 z_g = R.col(2), x_g = R.col(0);
  const Vec3 ye = y_e(n, motion);
  const Vec3 x_perp = x_g - x_g.dot(n) * n;    // Ω̄·x̂_g, eq. 1 with N = n̂
  r.objective = n.dot(-z_g) + ye.dot(x_perp);  // eq. 2
  r.gamma = std::acos(std::clamp(n.dot(-z_g), -1.0, 1.0));
  const double xp = x_perp.norm();
  r.phi = xp > 1e-12 ? std::acos(std::clamp(ye.dot(x_perp) / xp, -1.0, 1.0)) : M_PI / 2;
  return r;
}

WristResult optimize_wrist(const PsmKinematics& k, const Vec6& q0, const Vec3& p_des,
                           const Vec3& normal, const Vec3& motion, const WristOptimizerOptions& o) {
  const Vec3 n = normal.normalized();
  const Vec3 ye = y_e(n, motion);
  const Vec6 lo = k.lower().array() + o.limit_margin, hi = k.upper().array() - o.limit_margin;
  Vec6 q = q0.cwiseMax(lo).cwiseMin(hi);
  for (int it = 0; it < o.iterations; ++it) {
    Pose T;
    const Jacobian6 J = k.jacobian(q, &T);
    const Eigen::Matrix<double, 3, 6> Jp = J.topRows<3>();
    const Eigen::Matrix<double, 3, 6> Jw = J.bottomRows<3>();
    const Vec3 z_g = T.linear().col(2), x_g = T.linear().col(0);
    // ∂/∂q_i of eq. 2: the axes turn with ω_i = Jw.col(i): ∂ẑ = ω_i × ẑ, ∂x̂ = ω_i × x̂.
    Vec6 grad;
    for (int i = 0; i < 6; ++i) {
      const Vec3 w = Jw.col(i);
      const Vec3 dz = w.cross(z_g), dx = w.cross(x_g);
      grad[i] = -n.dot(dz) + ye.dot(dx - dx.dot(n) * n);
    }
    // Null space of the position task, and a pull back onto p_des.
    const Eigen::Matrix3d A = Jp * Jp.transpose() + 1e-9 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 6, 3> Jp_pinv = Jp.transpose() * A.inverse();
    const Mat6 N = Mat6::Identity() - Jp_pinv * Jp;
    const Vec6 dq = Jp_pinv * (o.position_gain * (p_des - T.translation())) + o.step * N * grad;
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  const Pose T = k.forward(q);
  WristResult r = wrist_objective(T.linear(), n, motion);
  r.q = q;
  r.position_error_m = (T.translation() - p_des).norm();
  return r;
}

}  // namespace vfreg::robot
