// Nonrigid CPD (Myronenko & Song 2010, Fig. 4): T(Y) = Y + G·W with a Gaussian (or Wendland)
// motion field regularized by λ.

#include <algorithm>
#include <cmath>

#include "em.hpp"
#include "motion_field.hpp"
#include "procrustes.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace detail {

std::unique_ptr<MotionField> make_motion_field(const Points& Y, const NonrigidOptions& o) {
  const Kernel gaussian{KernelKind::gaussian, o.beta};
  switch (o.solver) {
    case NonrigidSolver::dense:
      return make_dense(Y, gaussian, o.backend);
    case NonrigidSolver::lowrank:
      return make_lowrank(Y, gaussian, o);
    case NonrigidSolver::sparse:
      return make_sparse(
          Y, {KernelKind::wendland, o.wendland_support > 0.0 ? o.wendland_support : 3.0 * o.beta},
          o.backend);
    case NonrigidSolver::automatic:
      break;
  }
  if (Y.rows() <= o.dense_max_points) return make_dense(Y, gaussian, o.backend);
  return make_lowrank(Y, gaussian, o);
}
// PX with each centroid's pull PX_m − P1_m·T_m split along its normal n_m: the normal part kept,
// the tangential part scaled by `alpha` (point-to-plane when 0). No division by P1: finite as
// P1 → 0. A (near) zero normal keeps the isotropic pull.
Points plane_targets(const EStepResult& e, const Points& T, const Points& normals, double alpha) {
  Points out(T.rows(), 3);
  for (Eigen::Index m = 0; m < T.rows(); ++m) {
    const Eigen::RowVector3d base = e.P1[m] * T.row(m);
    const Eigen::RowVector3d pull = e.PX.row(m) - base;
    const Eigen::RowVector3d n = normals.row(m);
    if (n.squaredNorm() < 0.25) {  // no usable normal here: CPD's isotropic pull
      out.row(m) = e.PX.row(m);
      continue;
    }
    const Eigen::RowVector3d along = n * (pull.dot(n) / n.squaredNorm());
    out.row(m) = base + along + alpha * (pull - along);
  }
  return out;
}

}  // namespace detail

RegistrationResult register_nonrigid(const Points& X, const Points& Y, const NonrigidOptions& o) {
  const long long t0 = detail::now_ns();
  detail::validate(X, Y, o, "register_nonrigid");
  auto bad = [](const std::string& what) {
    throw RegistrationError(RegistrationError::Kind::invalid_input, what);
  };
  if (!(o.beta > 0.0) || !std::isfinite(o.beta)) bad("register_nonrigid: beta must be > 0");
  if (!(o.lambda > 0.0) || !std::isfinite(o.lambda)) bad("register_nonrigid: lambda must be > 0");
  if (o.rank < 0 || o.max_rank < 1) bad("register_nonrigid: rank must be >= 0 and max_rank >= 1");
  if (o.rank > Y.rows()) {
    bad("register_nonrigid: rank " + std::to_string(o.rank) + " is larger than the " +
        std::to_string(Y.rows()) + " points of the moving set");
  }
  if (!(o.eigen_tolerance > 0.0 && o.eigen_tolerance < 1.0))
    bad("register_nonrigid: eigen_tolerance must be in (0, 1)");
  if (o.wendland_support < 0.0) bad("register_nonrigid: wendland_support must be >= 0");
  if (!(o.regularization_sigma2 >= 0.0) || !std::isfinite(o.regularization_sigma2)) {
    bad("register_nonrigid: regularization_sigma2 must be >= 0");
  }
  if (!(o.tangential_weight >= 0.0 && o.tangential_weight <= 1.0))
    bad("register_nonrigid: tangential_weight must be in [0, 1]");
  detail::check_moving_normals(o.moving_normals, Y.rows(), "register_nonrigid");
  const bool to_planes = o.moving_normals.rows() != 0 && o.tangential_weight < 1.0;

  const detail::Frame frame = detail::make_frame(X, Y, o.normalize);
  const double scale2 = frame.normalization.scale * frame.normalization.scale;
  RegistrationStats stats;
  std::unique_ptr<detail::MotionField> field;
  geometry::Similarity S;  // the free similarity part, T(y) = S(y + v(y)), when asked for
  const double reg_floor = o.regularization_sigma2 / scale2;
  const bool with_similarity = o.rigid_part != RigidPart::none;
  detail::EmState state{frame.Y, detail::starting_sigma2(frame, o), {}};
  const detail::PhaseFactory factory = [&](const Points& Yp, bool coarse) {
    NonrigidOptions po = o;
    if (coarse) po.solver = NonrigidSolver::lowrank;  // a coarse field is smooth at large σ anyway
    const long long built = detail::now_ns();
    field = detail::make_motion_field(Yp, po);
    stats.seconds_setup += detail::seconds_since(built);
    stats.solver = field->name();
    stats.rank = field->rank();
    detail::Phase phase;
    const bool planes = to_planes && !coarse && Yp.rows() == Y.rows();
    phase.mstep = [&, Yp, planes](const Points& X, const EStepResult& e, Points& T,
                                  double& regularizer) {
      if (!with_similarity) {
        // Fig. 4: W from the solver at this σ², T = Y + G·W, then σ² from the weighted residuals.
        if (planes) {
          EStepResult toward = e;
          toward.PX = detail::plane_targets(e, Points(Yp + field->displacement()), o.moving_normals,
                                            o.tangential_weight);
          field->solve(toward, Yp, std::max(e.sigma2, reg_floor), o.lambda);
        } else {
          field->solve(e, Yp, std::max(e.sigma2, reg_floor), o.lambda);
        }
        T = Yp + field->displacement();
      } else {
        // T(y) = S(y + v(y)) with only v penalized: the similarity by Procrustes against Y + v,
        // then v from the data taken back through S⁻¹ (where σ² is σ²/s²).
        const Points U = Yp + field->displacement();
        S = detail::procrustes(detail::moments(X, U, e), o.rigid_part == RigidPart::similarity).S;
        EStepResult back = e;
        back.PX = ((e.PX - e.P1 * S.t.transpose()) * S.R) / S.s;
        if (planes) back.PX = detail::plane_targets(back, U, o.moving_normals, o.tangential_weight);
        field->solve(back, Yp, std::max(e.sigma2, reg_floor) / (S.s * S.s), o.lambda);
        T = S.apply(Points(Yp + field->displacement()));
      }
      regularizer = 0.5 * o.lambda * field->penalty();
      return detail::residual_sigma2(X, e, T);
    };
    phase.carry = [&](const Points& Yall) {
      const NonrigidStage s = field->stage(geometry::Normalization{});
      const Points moved =
          Yall + kernel_apply(Yall, s.centers, s.coefficients, s.kernel, o.backend);
      return with_similarity ? S.apply(moved) : moved;
    };
    return phase;
  };
  stats.seconds_setup = detail::seconds_since(t0);
  detail::run_coarse_to_fine(frame, o, factory, state, stats);

  RegistrationResult r;
  r.transform = Transform({field->stage(frame.normalization)});
  if (with_similarity) r.transform.append(RigidStage{detail::denormalize(S, frame.normalization)});
  r.moved = frame.normalization.undo(state.TY);
  r.correspondences = detail::final_correspondences(frame, state, o);
  r.stats = std::move(stats);
  r.stats.seconds_total = detail::seconds_since(t0);
  return r;
}

}  // namespace vfreg::registration
