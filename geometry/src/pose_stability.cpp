#include "vfreg/geometry/pose_stability.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfreg::geometry {

PoseStability::PoseStability(const Points& points, const Points& normals, double regularization) {
  if (points.rows() == 0 || normals.rows() != points.rows())
    throw std::invalid_argument("PoseStability: " + std::to_string(points.rows()) + " points and " +
                                std::to_string(normals.rows()) + " normals (at least one of each, as many)");
  if (!(regularization > 0.0) || !std::isfinite(regularization))
    throw std::invalid_argument("PoseStability: regularization must be > 0");
  require_finite(points, "PoseStability points");
  require_finite(normals, "PoseStability normals");
  const double n = static_cast<double>(points.rows());
  centre_ = points.colwise().mean().transpose();
  radius_ = std::sqrt((points.rowwise() - centre_.transpose()).rowwise().squaredNorm().sum() / n);
  if (!(radius_ > 0.0)) radius_ = 1.0;  // one point (or all at one place): rotations unit-scaled
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 u = (points.row(i).transpose() - centre_) / radius_, nrm = normals.row(i).transpose();
    Eigen::Matrix<double, 6, 1> j;
    j << u.cross(nrm), nrm;  // n·(ω × u + t) = ω·(u × n) + t·n
    H.noalias() += j * j.transpose();
  }
  H /= n;
  H.diagonal().array() += regularization;
  covariance_ = H.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

double PoseStability::sensitivity(const Vec3& q) const {
  const Vec3 u = (q - centre_) / radius_;
  Eigen::Matrix<double, 3, 6> A;
  A.leftCols<3>() << 0, u.z(), -u.y(), -u.z(), 0, u.x(), u.y(), -u.x(), 0;  // ω ↦ ω × u
  A.rightCols<3>().setIdentity();
  return std::sqrt((A * covariance_ * A.transpose()).trace());
}

}  // namespace vfreg::geometry
