// Rigid and affine CPD (Myronenko & Song 2010, Figs. 2 and 3).

#include <Eigen/SVD>
#include <cmath>

#include "em.hpp"
#include "procrustes.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

using detail::moments;
using detail::Moments;
using geometry::Mat3;

RegistrationResult finish(const detail::Frame& frame, const Points& Y, const CommonOptions& o,
                          const detail::EmState& state, Stage stage, RegistrationStats stats,
                          long long t0) {
  RegistrationResult r;
  r.transform = Transform({std::move(stage)});
  r.moved = r.transform.apply(Y);
  r.correspondences = detail::final_correspondences(frame, state, o);
  r.stats = std::move(stats);
  r.stats.seconds_total = detail::seconds_since(t0);
  return r;
}

}  // namespace

RegistrationResult register_rigid(const Points& X, const Points& Y, const RigidOptions& o) {
  const long long t0 = detail::now_ns();
  detail::validate(X, Y, o, "register_rigid");
  detail::check_moving_normals(o.moving_normals, Y.rows(), "register_rigid");
  const bool to_planes = o.moving_normals.rows() != 0 && !o.scale;
  const detail::Frame frame = detail::make_frame(X, Y, o.normalize);
  RegistrationStats stats;
  stats.solver = "rigid";
  geometry::Similarity S;
  detail::EmState state{frame.Y, detail::starting_sigma2(frame, o), {}};
  stats.seconds_setup = detail::seconds_since(t0);
  const detail::PhaseFactory factory = [&](const Points& Yp, bool coarse) {
    detail::Phase phase;
    const bool planes = to_planes && !coarse && Yp.rows() == Y.rows();
    phase.mstep = [&, Yp, planes](const Points& X, const EStepResult& e, Points& T, double&) {
      const Moments m = moments(X, Yp, e);
      const detail::Procrustes p = detail::procrustes(m, o.scale);  // Fig. 2
      S = p.S;
      if (!planes) {
        T = S.apply(Yp);
        return (m.xPx - 2.0 * S.s * p.trAR + S.s * S.s * p.yPy) / (e.Np * 3.0);
      }
      S = detail::plane_refine(e, Yp, o.moving_normals, S);
      T = S.apply(Yp);
      return detail::residual_sigma2(X, e, T);
    };
    phase.carry = [&](const Points& Yall) { return S.apply(Yall); };
    return phase;
  };
  detail::run_coarse_to_fine(frame, o, factory, state, stats);
  return finish(frame, Y, o, state, RigidStage{detail::denormalize(S, frame.normalization)},
                std::move(stats), t0);
}

RegistrationResult register_affine(const Points& X, const Points& Y, const AffineOptions& o) {
  const long long t0 = detail::now_ns();
  detail::validate(X, Y, o, "register_affine");
  if (Y.rows() < 4) {
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_affine: the moving set needs at least 4 points");
  }
  const detail::Frame frame = detail::make_frame(X, Y, o.normalize);
  RegistrationStats stats;
  stats.solver = "affine";
  Mat3 B = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  detail::EmState state{frame.Y, detail::starting_sigma2(frame, o), {}};
  stats.seconds_setup = detail::seconds_since(t0);
  const detail::PhaseFactory factory = [&](const Points& Yp, bool) {
    detail::Phase phase;
    phase.mstep = [&, Yp](const Points& X, const EStepResult& e, Points& T, double&) {
      const Moments m = moments(X, Yp, e);
      // Fig. 3: B = (X̂ᵀPᵀŶ)(Ŷᵀd(P1)Ŷ)⁻¹.
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(m.YPY);
      if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2))) {
        throw RegistrationError(
            RegistrationError::Kind::numerical,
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
  detail::run_coarse_to_fine(frame, o, factory, state, stats);
  // Caller's frame: x = s·(B·(y − c)/s + t) + c = B·y + s·t + c − B·c.
  const geometry::Normalization& n = frame.normalization;
  AffineStage stage{B, n.scale * t + n.center - B * n.center};
  return finish(frame, Y, o, state, stage, std::move(stats), t0);
}

}  // namespace vfreg::registration
