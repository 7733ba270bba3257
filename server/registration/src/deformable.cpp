#include "vfreg/registration/deformable.hpp"

#include <cmath>

#include "em.hpp"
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
  if (!(o.beta_mm > 0.0))
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_deformable: beta_mm must be > 0");
  if (!(o.coverage_mm >= 0.0) || !(o.unexplored_weight >= 0.0)) {
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_deformable: coverage_mm and unexplored_weight must be >= 0");
  }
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

RigidStart deformable_rigid_stage(const PointSet& X, const PointSet& Y, const DeformableOptions& o) {
  const long long t0 = detail::now_ns();
  check(o);
  RigidStart start;
  RegistrationResult& rigid = start.rigid;
  RigidOptions ro = o.rigid;
  ro.backend = o.backend;
  relay(o, start.done, ro.progress, "rigid");
  rigid = register_rigid(X.points, Y.points, ro);
  const double reach =
      o.coverage_mm > 0.0 ? o.coverage_mm : o.coverage_sigmas * std::sqrt(rigid.stats.sigma2);
  if (reach > 0.0 && rigid.stats.termination != Termination::cancelled) {
    // Which model points the data reach after a first alignment; then align again without the rest.
    start.cover = coverage(X.points, rigid.moved, reach, o.unexplored_weight);
    ro.centroid_weights = start.cover;
    relay(o, start.done, ro.progress, "rigid, weighted");  // unexplored points muted
    start.done.add_work(rigid.stats);
    if (o.weighted_rigid_from_first) {  // on from the first pose: its stage, then this one's
      RegistrationResult second = register_rigid(X.points, rigid.moved, ro);
      std::vector<Stage> stages = rigid.transform.stages();
      stages.insert(stages.end(), second.transform.stages().begin(), second.transform.stages().end());
      second.transform = Transform(std::move(stages));
      rigid = std::move(second);
    } else {  // again from the start
      rigid = register_rigid(X.points, Y.points, ro);
    }
  }
  start.done.add_work(rigid.stats);
  start.seconds = detail::seconds_since(t0);
  return start;
}

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& o) {
  return register_deformable(X, Y, o, deformable_rigid_stage(X, Y, o));
}

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& o, const RigidStart& start) {
  const long long t0 = detail::now_ns();
  check(o);
  const RegistrationResult& rigid = start.rigid;
  if (rigid.stats.termination == Termination::cancelled) {
    RegistrationResult r = rigid;  // its stats, with every rigid pass's work instead of its own
    r.stats.add_work(rigid.stats, -1);
    r.stats.add_work(start.done);
    return r;
  }
  if (rigid.moved.rows() != Y.size() || (start.cover.size() != 0 && start.cover.size() != Y.size()))
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_deformable: a rigid stage of another moving set");
  const Eigen::VectorXd& cover = start.cover;
  const RegistrationStats& done = start.done;
  // The nonrigid stage from the rigid alignment and its σ², in the caller's units.
  const detail::Frame frame = detail::make_frame(X.points, rigid.moved, true);
  NonrigidOptions no;
  no.backend = o.backend;
  no.w = o.w;
  no.max_iterations = o.max_iterations;
  no.tolerance = o.tolerance;
  no.solver = o.solver;
  no.rank = o.rank;
  no.beta = o.beta_mm / frame.normalization.scale;
  no.lambda = o.lambda;
  no.sigma2 = rigid.stats.sigma2;
  no.centroid_weights = cover;
  no.rigid_part = o.rigid_part;
  no.regularization_sigma2 = o.regularization_sigma_mm * o.regularization_sigma_mm;
  no.tangential_weight = o.tangential_weight;
  if (no.tangential_weight < 1.0 && Y.size() >= 3) {
    // Y's normals (estimated from its points where it has none: a bare .txt / .xyz model) turned
    // with the rigid stage, into the frame of the set the nonrigid stage moves.
    if (Y.has_normals()) {
      geometry::Points n = Y.normals;
      for (const Stage& s : rigid.transform.stages())  // one rigid stage, or two chained
        n = std::get<RigidStage>(s).similarity.apply_to_normals(n);
      no.moving_normals = std::move(n);
    } else {
      no.moving_normals = geometry::estimate_normals(rigid.moved);
    }
  }
  relay(o, done, no.progress, "nonrigid");
  RegistrationResult r = register_nonrigid(X.points, rigid.moved, no);
  std::vector<Stage> stages = rigid.transform.stages();
  stages.insert(stages.end(), r.transform.stages().begin(), r.transform.stages().end());
  r.transform = Transform(std::move(stages));
  r.stats.add_work(done);
  r.stats.solver = "rigid+" + r.stats.solver;
  r.stats.seconds_total = start.seconds + detail::seconds_since(t0);
  return r;
}

}  // namespace vfreg::registration
