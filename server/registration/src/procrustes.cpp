#include "procrustes.hpp"

#include <Eigen/SVD>
#include <algorithm>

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

geometry::Similarity plane_refine(const EStepResult& e, const Points& Y, const Points& normals,
                                  geometry::Similarity S, int steps, double damping) {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const double floor = 1e-12 * std::max(e.Np, 1e-300);
  for (int step = 0; step < steps; ++step) {
    const Points T = S.apply(Y);
    const geometry::Vec3 c = (T.transpose() * e.P1) / std::max(e.Np, 1e-300);
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (Eigen::Index m = 0; m < Y.rows(); ++m) {
      const double p = e.P1[m];
      const geometry::Vec3 n0 = normals.row(m).transpose();
      if (!(p > floor) || n0.squaredNorm() < 0.25) continue;
      const geometry::Vec3 n = S.R * n0.normalized(), y = T.row(m).transpose();
      const double r = n.dot(e.PX.row(m).transpose() / p - y);
      Vec6 J;
      J << (y - c).cross(n), n;
      H.selfadjointView<Eigen::Lower>().rankUpdate(J, p);
      g += p * r * J;
    }
    H = H.selfadjointView<Eigen::Lower>();
    const double mu = damping * H.trace() / 6.0;
    if (!(mu > 0.0)) break;  // nothing to fit
    const Vec6 d = (H + mu * Mat6::Identity()).ldlt().solve(g);
    if (!d.allFinite()) break;
    const geometry::Vec3 w = d.head<3>();
    geometry::Similarity delta;  // x ↦ R_w·(x − c) + c + t
    delta.R = w.norm() > 0.0 ? geometry::rotation_about(w, w.norm()) : geometry::Mat3::Identity();
    delta.t = c + d.tail<3>() - delta.R * c;
    S = delta.compose(S);
  }
  return S;
}

geometry::Similarity denormalize(const geometry::Similarity& s, const geometry::Normalization& n) {
  geometry::Similarity out;
  out.R = s.R;
  out.s = s.s;
  out.t = n.scale * s.t + n.center - s.s * (s.R * n.center);
  return out;
}

}  // namespace vfreg::registration::detail
