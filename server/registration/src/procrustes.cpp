#include "procrustes.hpp"

#include <Eigen/SVD>

namespace vfreg::registration::detail {

Moments moments(const Points& X, const Points& Y, const EStepResult& e) {
  Moments m;
  m.mu_x = (X.transpose() * e.Pt1) / e.Np;
  m.mu_y = (Y.transpose() * e.P1) / e.Np;
  m.A = e.PX.transpose() * Y - e.Np * m.mu_x * m.mu_y.transpose();
  m.xPx = (X.rowwise().squaredNorm().transpose() * e.Pt1)(0) - e.Np * m.mu_x.squaredNorm();
  m.YPY = Y.transpose() * e.P1.asDiagonal() * Y - e.Np * m.mu_y * m.mu_y.transpose();
  return m;
}

Procrustes procrustes(const Moments& m, bool scale) {
  Procrustes p;
  const Eigen::JacobiSVD<geometry::Mat3> svd(m.A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  geometry::Mat3 C = geometry::Mat3::Identity();
  C(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  p.S.R = svd.matrixU() * C * svd.matrixV().transpose();
  p.trAR = (m.A.transpose() * p.S.R).trace();
  p.yPy = m.YPY.trace();
  p.S.s = scale && p.yPy > 0.0 ? p.trAR / p.yPy : 1.0;
  p.S.t = m.mu_x - p.S.s * (p.S.R * m.mu_y);
  return p;
}

geometry::Similarity denormalize(const geometry::Similarity& s, const geometry::Normalization& n) {
  geometry::Similarity out;
  out.R = s.R;
  out.s = s.s;
  out.t = n.scale * s.t + n.center - s.s * (s.R * n.center);
  return out;
}

}  // namespace vfreg::registration::detail
