#pragma once
// The motion/force projections of eq. 1: Ω = N(NᵀN)⁻¹Nᵀ projects on the force-controlled
// directions N (m × r), Ω̄ = I − Ω on the motion-controlled rest. Fixed sizes: real-time safe.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace vfreg::robot {

// Eq. 1 for a task space of M dimensions and R force-controlled directions (the columns of N,
// linearly independent). r = 1 with N = n_d in vfreg.
template <int M, int R>
Eigen::Matrix<double, M, M> force_projection(const Eigen::Matrix<double, M, R>& N) {
  const Eigen::Matrix<double, R, R> NtN = N.transpose() * N;
  return N * NtN.ldlt().solve(N.transpose());
}

template <int M, int R>
Eigen::Matrix<double, M, M> motion_projection(const Eigen::Matrix<double, M, R>& N) {
  return Eigen::Matrix<double, M, M>::Identity() - force_projection<M, R>(N);
}

// The r = 1 case: Ω = n nᵀ / (nᵀn). A zero n gives Ω = 0 (no force control).
inline Eigen::Matrix3d force_projection(const Eigen::Vector3d& n) {
  const double nn = n.squaredNorm();
  return nn > 0.0 ? Eigen::Matrix3d(n * n.transpose() / nn) : Eigen::Matrix3d::Zero();
}
inline Eigen::Matrix3d motion_projection(const Eigen::Vector3d& n) {
  return Eigen::Matrix3d::Identity() - force_projection(n);
}

}  // namespace vfreg::robot
