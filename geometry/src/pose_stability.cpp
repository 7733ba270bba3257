#include "vfreg/geometry/pose_stability.hpp"

#include <algorithm>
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
  const Vec3 centre = points.colwise().mean().transpose();
  double radius =
      std::sqrt((points.rowwise() - centre.transpose()).rowwise().squaredNorm().sum() / n);
  if (!(radius > 0.0)) radius = 1.0;  // one point (or all at one place): rotations unit-scaled
  frame_ = {centre, radius, n};
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 u = (points.row(i).transpose() - centre) / radius, nrm = normals.row(i).transpose();
    Eigen::Matrix<double, 6, 1> j;
    j << u.cross(nrm), nrm;  // n·(ω × u + t) = ω·(u × n) + t·n
    H.noalias() += j * j.transpose();
  }
  H /= n;
  H.diagonal().array() += regularization;
  covariance_ = H.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

void PoseInformation::add(const Vec3& p, const Vec3& n) {
  if (count_ == 0) origin_ = p;
  const Vec3 q = p - origin_;
  Eigen::Matrix<double, 6, 1> j;
  j << q.cross(n), n;
  JJ_.noalias() += j * j.transpose();
  sum_ += q;
  sum2_ += q.squaredNorm();
  ++count_;
}

void PoseInformation::add_all(const Points& points, const Points& normals) {
  if (normals.rows() != points.rows())
    throw std::invalid_argument("PoseInformation: " + std::to_string(points.rows()) +
                                " points and " + std::to_string(normals.rows()) + " normals");
  require_finite(points, "PoseInformation points");
  require_finite(normals, "PoseInformation normals");
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    add(points.row(i).transpose(), normals.row(i).transpose());
}

namespace {

void require_samples(const PoseInformation& info, double regularization) {
  if (info.count() == 0) throw std::invalid_argument("PoseStability: no samples");
  if (!(regularization > 0.0) || !std::isfinite(regularization))
    throw std::invalid_argument("PoseStability: regularization must be > 0");
}

}  // namespace

PoseStability::PoseStability(const PoseInformation& info, double regularization) {
  require_samples(info, regularization);
  const double n = static_cast<double>(info.count_);
  const Vec3 c = info.sum_ / n;  // relative to the origin
  frame_.radius = std::sqrt(std::max(0.0, info.sum2_ / n - c.squaredNorm()));
  if (!(frame_.radius > 0.0)) frame_.radius = 1.0;
  frame_.centre = info.origin_ + c;
  frame_.count = n;
  solve(info, regularization);
}

PoseStability::PoseStability(const PoseInformation& info, const PoseFrame& frame,
                             double regularization) {
  require_samples(info, regularization);
  if (!frame.centre.allFinite() || !(frame.radius > 0.0) || !std::isfinite(frame.radius) ||
      !(frame.count > 0.0) || !std::isfinite(frame.count))
    throw std::invalid_argument("PoseStability: a frame with a NaN/Inf, or a radius or count <= 0");
  frame_ = frame;
  solve(info, regularization);
}

void PoseStability::solve(const PoseInformation& info, double regularization) {
  // J = M J₀: (q − c) × n / r = (q × n − [c]× n) / r with q, c relative to the origin; the
  // normal rows unchanged.
  const Vec3 c = frame_.centre - info.origin_;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Identity();
  M.topLeftCorner<3, 3>() /= frame_.radius;
  M.topRightCorner<3, 3>() << 0, c.z(), -c.y(), -c.z(), 0, c.x(), c.y(), -c.x(), 0;  // −[c]×
  M.topRightCorner<3, 3>() /= frame_.radius;
  Eigen::Matrix<double, 6, 6> H = M * (info.JJ_ / frame_.count) * M.transpose();
  H.diagonal().array() += regularization;
  covariance_ = H.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

double PoseStability::sensitivity(const Vec3& q) const {
  const Vec3 u = (q - frame_.centre) / frame_.radius;
  Eigen::Matrix<double, 3, 6> A;
  A.leftCols<3>() << 0, u.z(), -u.y(), -u.z(), 0, u.x(), u.y(), -u.x(), 0;  // ω ↦ ω × u
  A.rightCols<3>().setIdentity();
  return std::sqrt((A * covariance_ * A.transpose()).trace());
}

}  // namespace vfreg::geometry
