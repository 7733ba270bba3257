// Rigid and affine CPD (Myronenko & Song 2010, Figs. 2 and 3).

#include <Eigen/SVD>
#include <cmath>

#include "em.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

using geometry::Mat3;

// Weighted means and the cross-covariance X̂ᵀPᵀŶ, computed from P1, Pt1 and PX alone.
struct Moments {
  Vec3 mu_x, mu_y;
  Mat3 A;        // X̂ᵀ·Pᵀ·Ŷ
  double xPx;    // tr(X̂ᵀ d(Pᵀ1) X̂)
  Mat3 YPY;      // Ŷᵀ d(P1) Ŷ
};

Moments moments(const Points& X, const Points& Y, const EStepResult& e) {
  Moments m;
  m.mu_x = (X.transpose() * e.Pt1) / e.Np;
  m.mu_y = (Y.transpose() * e.P1) / e.Np;
  m.A = e.PX.transpose() * Y - e.Np * m.mu_x * m.mu_y.transpose();
  m.xPx = (X.rowwise().squaredNorm().transpose() * e.Pt1)(0) - e.Np * m.mu_x.squaredNorm();
  m.YPY = Y.transpose() * e.P1.asDiagonal() * Y - e.Np * m.mu_y * m.mu_y.transpose();
  return m;
}

RegistrationResult finish(const detail::Frame& frame, const Points& Y, const CommonOptions& o, double sigma2,
                          const Points& TY, Stage stage, RegistrationStats stats, long long t0) {
  RegistrationResult r;
  r.transform = Transform({std::move(stage)});
  r.moved = r.transform.apply(Y);
  r.correspondences = detail::final_correspondences(frame, TY, sigma2, o);
  r.stats = std::move(stats);
  r.stats.seconds_total = detail::seconds_since(t0);
  return r;
}

// Similarity in the caller's frame from one in the normalized frame: N⁻¹ ∘ S ∘ N.
geometry::Similarity denormalize(const geometry::Similarity& s, const geometry::Normalization& n) {
  geometry::Similarity out;
  out.R = s.R;
  out.s = s.s;
  out.t = n.scale * s.t + n.center - s.s * (s.R * n.center);
  return out;
}

}  // namespace

RegistrationResult register_rigid(const Points& X, const Points& Y, const RigidOptions& o) {
  const long long t0 = detail::now_ns();
  detail::validate(X, Y, o, "register_rigid");
  const detail::Frame frame = detail::make_frame(X, Y, o.normalize);
  const double scale2 = frame.normalization.scale * frame.normalization.scale;
  RegistrationStats stats;
  stats.solver = "rigid";
  geometry::Similarity S;
  Points TY = frame.Y;
  const double sigma2_0 = o.sigma2 > 0.0 ? o.sigma2 / scale2 : detail::initial_sigma2(frame.X, frame.Y);
  stats.seconds_setup = detail::seconds_since(t0);
  const detail::PhaseFactory factory = [&](const Points& Yp, bool) {
    detail::Phase phase;
    phase.mstep = [&, Yp](const Points& X, const EStepResult& e, Points& T, double&) {
      const Moments m = moments(X, Yp, e);
      // Fig. 2: R = U·diag(1, 1, det(UVᵀ))·Vᵀ from the SVD of A.
      const Eigen::JacobiSVD<Mat3> svd(m.A, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Mat3 C = Mat3::Identity();
      C(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
      S.R = svd.matrixU() * C * svd.matrixV().transpose();
      const double trAR = (m.A.transpose() * S.R).trace(), yPy = m.YPY.trace();
      S.s = o.scale && yPy > 0.0 ? trAR / yPy : 1.0;
      S.t = m.mu_x - S.s * (S.R * m.mu_y);
      T = S.apply(Yp);
      return (m.xPx - 2.0 * S.s * trAR + S.s * S.s * yPy) / (e.Np * 3.0);
    };
    phase.carry = [&](const Points& Yall) { return S.apply(Yall); };
    return phase;
  };
  const double sigma2 = detail::run_coarse_to_fine(frame, sigma2_0, o, factory, TY, stats);
  return finish(frame, Y, o, sigma2, TY, RigidStage{denormalize(S, frame.normalization)}, std::move(stats), t0);
}

RegistrationResult register_affine(const Points& X, const Points& Y, const AffineOptions& o) {
  const long long t0 = detail::now_ns();
  detail::validate(X, Y, o, "register_affine");
  if (Y.rows() < 4) {
    throw RegistrationError(RegistrationError::Kind::invalid_input, "register_affine: the moving set needs at least 4 points");
  }
  const detail::Frame frame = detail::make_frame(X, Y, o.normalize);
  const double scale2 = frame.normalization.scale * frame.normalization.scale;
  RegistrationStats stats;
  stats.solver = "affine";
  Mat3 B = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Points TY = frame.Y;
  const double sigma2_0 = o.sigma2 > 0.0 ? o.sigma2 / scale2 : detail::initial_sigma2(frame.X, frame.Y);
  stats.seconds_setup = detail::seconds_since(t0);
  const detail::PhaseFactory factory = [&](const Points& Yp, bool) {
    detail::Phase phase;
    phase.mstep = [&, Yp](const Points& X, const EStepResult& e, Points& T, double&) {
      const Moments m = moments(X, Yp, e);
      // Fig. 3: B = (X̂ᵀPᵀŶ)(Ŷᵀd(P1)Ŷ)⁻¹.
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(m.YPY);
      if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2))) {
        throw RegistrationError(RegistrationError::Kind::numerical,
                                "register_affine: the weighted moving set is planar or degenerate; an affine map is "
                                "undetermined (use rigid or nonrigid)");
      }
      B = m.A * m.YPY.inverse();
      t = m.mu_x - B * m.mu_y;
      T = Yp * B.transpose();
      T.rowwise() += t.transpose();
      return (m.xPx - (m.A * B.transpose()).trace()) / (e.Np * 3.0);
    };
    phase.carry = [&](const Points& Yall) {
      Points T = Yall * B.transpose();
      T.rowwise() += t.transpose();
      return T;
    };
    return phase;
  };
  const double sigma2 = detail::run_coarse_to_fine(frame, sigma2_0, o, factory, TY, stats);
  // Caller's frame: x = s·(B·(y − c)/s + t) + c = B·y + s·t + c − B·c.
  const geometry::Normalization& n = frame.normalization;
  AffineStage stage{B, n.scale * t + n.center - B * n.center};
  return finish(frame, Y, o, sigma2, TY, stage, std::move(stats), t0);
}

}  // namespace vfreg::registration
