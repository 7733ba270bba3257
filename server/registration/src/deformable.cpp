#include "vfreg/registration/deformable.hpp"

#include <algorithm>
#include <cmath>

#include "em.hpp"
#include "moved_normals.hpp"
#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

// Model points with data within `radius` of where the alignment put them weigh 1, others `low`.
Eigen::VectorXd coverage(const Points& X, const Points& moved, double radius, double low) {
  const geometry::KdTree data(X);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(moved.rows(), low);
  for (Eigen::Index m = 0; m < moved.rows(); ++m) {
    if (data.nearest(moved.row(m).transpose()).distance2 < radius * radius) w[m] = 1.0;
  }
  return w;
}

void check(const DeformableOptions& o) {
  auto bad = [](const char* what) {
    throw RegistrationError(RegistrationError::Kind::invalid_input, what);
  };
  if (!(o.beta_mm > 0.0)) bad("register_deformable: beta_mm must be > 0");
  if (!(o.coverage_mm >= 0.0) || !(o.unexplored_weight >= 0.0))
    bad("register_deformable: coverage_mm and unexplored_weight must be >= 0");
  if (!(o.bend_beta_mm >= 0.0) || !std::isfinite(o.bend_beta_mm))
    bad("register_deformable: bend_beta_mm must be >= 0 (0: no bending stage)");
  if (o.bend_beta_mm > 0.0 && !(o.bend_lambda > 0.0 && std::isfinite(o.bend_lambda)))
    bad("register_deformable: bend_lambda must be > 0");
  if (o.warm_pose && !(o.warm_pose->R.allFinite() && o.warm_pose->t.allFinite()))
    bad("register_deformable: warm_pose must be finite");
  if (o.warm_pose && !(o.warm_sigma_mm > 0.0 && std::isfinite(o.warm_sigma_mm)))
    bad("register_deformable: warm_sigma_mm must be finite and > 0");
  if (!(o.bend_min_flatness >= 0.0 && o.bend_min_flatness <= 1.0))
    bad("register_deformable: bend_min_flatness must be in [0, 1]");
}

// `start` was made for Y (deformable_start on the same moving set).
void check_start(const DeformableStart& start, const PointSet& Y, const char* who) {
  if (start.aligned.moved.rows() != Y.size() ||
      (start.cover.size() != 0 && start.cover.size() != Y.size()))
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            std::string(who) + ": a start of another moving set");
}

// Y's normals where `start` put it: the ones the start keeps, or found again for a start made
// elsewhere (an older or hand-made DeformableStart).
Points start_normals(const PointSet& Y, const DeformableStart& start) {
  return start.normals.rows() == Y.size() ? start.normals : detail::moved_normals(Y, start.aligned);
}

// The mean of the unit normals, weighted by `cover` (empty: all 1); its length says how flat the
// set is: 1 for a plane, 1/2 for a hemisphere, about 0 for a closed surface.
Eigen::RowVector3d mean_normal(const Points& normals, const Eigen::VectorXd& cover) {
  Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
  double weight = 0.0;
  for (Eigen::Index m = 0; m < normals.rows(); ++m) {
    const double len = normals.row(m).norm(), c = cover.size() ? cover[m] : 1.0;
    if (!(len > 0.0)) continue;
    sum += c * normals.row(m) / len;
    weight += c;
  }
  return weight > 0.0 ? Eigen::RowVector3d(sum / weight) : Eigen::RowVector3d::Zero();
}

// The nonrigid stages' shared options in the frame of X and the set they move.
NonrigidOptions stage_options(const DeformableOptions& o, const detail::Frame& frame, double sigma2,
                              const Eigen::VectorXd& cover) {
  NonrigidOptions no;
  no.backend = o.backend;
  no.w = o.w;
  no.max_iterations = o.max_iterations;
  no.tolerance = o.tolerance;
  no.solver = o.solver;
  no.rank = o.rank;
  no.beta = o.beta_mm / frame.normalization.scale;
  no.lambda = o.lambda;
  no.sigma2 = sigma2;
  no.centroid_weights = cover;
  no.rigid_part = o.rigid_part;
  no.regularization_sigma2 = o.regularization_sigma_mm * o.regularization_sigma_mm;
  no.tangential_weight = o.tangential_weight;
  return no;
}

// `first`'s stages, then `then`'s: the transform of one stage run on another's output.
Transform chain(const Transform& first, const Transform& then) {
  std::vector<Stage> stages = first.stages();
  stages.insert(stages.end(), then.stages().begin(), then.stages().end());
  return Transform(std::move(stages));
}

// Progress of a stage, numbered on from the stages before (`done`).
void relay(const DeformableOptions& o, const RegistrationStats& done, ProgressCallback& target,
           const char* stage) {
  if (!o.progress) return;
  target = [&o, &done, stage](const IterationInfo& i) {
    IterationInfo shifted = i;
    shifted.iteration += done.iterations;
    shifted.stage = stage;
    return o.progress(shifted);
  };
}

}  // namespace

DeformableStart deformable_start(const PointSet& X, const PointSet& Y, const DeformableOptions& o) {
  const long long t0 = detail::now_ns();
  check(o);
  DeformableStart start;
  RegistrationResult& aligned = start.aligned;  // the last pass so far
  RigidOptions ro = o.rigid;
  ro.backend = o.backend;
  GlobalStartOptions so = o.global_start;
  if (o.warm_pose) {  // the previous batch's pose, its basin's σ
    start.global.hypotheses.push_back(score_pose(X, Y, *o.warm_pose, so));
    so.start_sigma_mm = o.warm_sigma_mm;
  } else {
    start.global = global_start(X, Y, so);
  }
  relay(o, start.done, ro.progress, "rigid");
  if (!start.global.hypotheses.empty() && Y.size() >= 3) {
    // From the best hypothesis, point-to-plane (RigidOptions::moving_normals): point-to-point
    // M-steps from it let the scan's edge pull the unexplored model along a flank by millimetres.
    ro.moving_normals = Y.has_normals() ? Y.normals : geometry::estimate_normals(Y.points);
  }
  aligned = rigid_from_start(X.points, Y.points, ro, start.global, so);
  const double reach =
      o.coverage_mm > 0.0 ? o.coverage_mm : o.coverage_sigmas * std::sqrt(aligned.stats.sigma2);
  if (reach > 0.0 && aligned.stats.termination != Termination::cancelled) {
    // Which model points the data reach after a first alignment; then align again without the rest.
    start.cover = coverage(X.points, aligned.moved, reach, o.unexplored_weight);
    ro.centroid_weights = start.cover;
    relay(o, start.done, ro.progress, "rigid, weighted");  // unexplored points muted
    start.done.add_work(aligned.stats);
    if (o.weighted_rigid_from_first) {  // on from the first pose: its stage, then this one's
      // The planes where the first pass (the start's pose included) put the model, not Y's own.
      if (ro.moving_normals.rows() == Y.size())
        ro.moving_normals = detail::moved_normals(Y, aligned);
      RegistrationResult second = register_rigid(X.points, aligned.moved, ro);
      second.transform = chain(aligned.transform, second.transform);
      aligned = std::move(second);
    } else {  // again from the start
      aligned = rigid_from_start(X.points, Y.points, ro, start.global, so);
    }
  }
  start.done.add_work(aligned.stats);
  if (aligned.stats.termination != Termination::cancelled && Y.size() >= 3)
    start.normals = detail::moved_normals(Y, aligned);
  start.seconds = detail::seconds_since(t0);
  return bend_start(X, Y, o, std::move(start));  // as it is where no bending stage runs
}

DeformableStart bend_start(const PointSet& X, const PointSet& Y, const DeformableOptions& o,
                           DeformableStart start) {
  const long long t0 = detail::now_ns();
  check(o);
  RegistrationResult& aligned = start.aligned;
  if (start.bent || !(o.bend_beta_mm > 0.0) ||
      aligned.stats.termination == Termination::cancelled || Y.size() < 3)
    return start;
  check_start(start, Y, "bend_start");
  const Eigen::RowVector3d up = mean_normal(start_normals(Y, start), start.cover);
  if (!(up.norm() >= o.bend_min_flatness && up.norm() > 0.0)) return start;
  // The bending stage: pulls along the patch's normal only, a wide field, its own rigid part.
  const detail::Frame frame = detail::make_frame(X.points, aligned.moved, true);
  NonrigidOptions bo = stage_options(o, frame, aligned.stats.sigma2, start.cover);
  bo.beta = o.bend_beta_mm / frame.normalization.scale;
  bo.lambda = o.bend_lambda;
  bo.moving_normals = up.normalized().replicate(Y.size(), 1);
  bo.tangential_weight = 0.0;
  relay(o, start.done, bo.progress, "bend");
  RegistrationResult bent = register_nonrigid(X.points, aligned.moved, bo);
  bent.transform = chain(aligned.transform, bent.transform);
  aligned = std::move(bent);
  start.normals = detail::moved_normals(Y, aligned);  // the bending stage's rigid part turned them
  start.bent = true;
  start.done.add_work(aligned.stats);
  start.seconds += detail::seconds_since(t0);
  return start;
}

RegistrationResult refine_rigid_start(const PointSet& X, const PointSet& Y,
                                      const DeformableOptions& o, const DeformableStart& start) {
  check(o);
  const RegistrationResult& aligned = start.aligned;
  if (aligned.stats.termination == Termination::cancelled || start.bent || Y.size() < 3)
    return aligned;
  check_start(start, Y, "refine_rigid_start");
  RigidOptions ro = o.rigid;
  ro.backend = o.backend;
  ro.scale = false;
  ro.sigma2 = aligned.stats.sigma2;  // on from where the start's EM ended
  ro.centroid_weights = start.cover;
  ro.moving_normals = start_normals(Y, start);
  relay(o, start.done, ro.progress, "rigid, to planes");
  RegistrationResult r = register_rigid(X.points, aligned.moved, ro);
  if (r.stats.termination == Termination::cancelled) return aligned;
  r.transform = chain(aligned.transform, r.transform);
  r.stats.add_work(aligned.stats);
  r.stats.seconds_total += aligned.stats.seconds_total;
  return r;
}

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& o) {
  return register_deformable(X, Y, o, deformable_start(X, Y, o));
}

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& o, const DeformableStart& start) {
  const long long t0 = detail::now_ns();
  check(o);
  const RegistrationResult& aligned = start.aligned;
  if (aligned.stats.termination == Termination::cancelled) {
    RegistrationResult r = aligned;  // its stats, with every pass's work instead of its own
    r.stats.add_work(aligned.stats, -1);
    r.stats.add_work(start.done);
    return r;
  }
  check_start(start, Y, "register_deformable");
  const RegistrationStats& done = start.done;
  // The nonrigid stage from the alignment and its σ², in the caller's units.
  const detail::Frame frame = detail::make_frame(X.points, aligned.moved, true);
  NonrigidOptions no = stage_options(o, frame, aligned.stats.sigma2, start.cover);
  if (start.bent) no.rigid_part = RigidPart::none;  // the bending stage found the pose
  if (no.tangential_weight < 1.0 && Y.size() >= 3) no.moving_normals = start_normals(Y, start);
  relay(o, done, no.progress, "nonrigid");
  RegistrationResult r = register_nonrigid(X.points, aligned.moved, no);
  r.transform = chain(aligned.transform, r.transform);
  r.stats.add_work(done);
  r.stats.solver = "rigid+" + r.stats.solver;
  r.stats.seconds_total = start.seconds + detail::seconds_since(t0);
  return r;
}

}  // namespace vfreg::registration
