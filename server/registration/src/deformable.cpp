#include "vfreg/registration/deformable.hpp"

#include <cmath>

#include "em.hpp"
#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

// Adds an earlier stage's work to a later stage's stats.
void accumulate(RegistrationStats& into, const RegistrationStats& from) {
  into.iterations += from.iterations;
  into.truncated_iterations += from.truncated_iterations;
  into.seconds_setup += from.seconds_setup;
  into.seconds_estep += from.seconds_estep;
  into.seconds_mstep += from.seconds_mstep;
  into.pairs += from.pairs;
}

// Model points with data within `radius` of where the alignment put them weigh 1, others `low`.
Eigen::VectorXd coverage(const Points& X, const Points& moved, double radius, double low) {
  const geometry::KdTree data(X);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(moved.rows(), low);
  for (Eigen::Index m = 0; m < moved.rows(); ++m) {
    if (data.nearest(moved.row(m).transpose()).distance2 < radius * radius) w[m] = 1.0;
  }
  return w;
}

}  // namespace

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& o) {
  const long long t0 = detail::now_ns();
  if (!(o.beta_mm > 0.0))
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_deformable: beta_mm must be > 0");
  if (!(o.coverage_mm >= 0.0) || !(o.unexplored_weight >= 0.0)) {
    throw RegistrationError(RegistrationError::Kind::invalid_input,
                            "register_deformable: coverage_mm and unexplored_weight must be >= 0");
  }
  RegistrationStats done;  // the stages before the current one
  // Progress of every stage, numbered on from the stages before.
  auto relay = [&](ProgressCallback& target, const char* stage) {
    if (!o.progress) return;
    target = [&, stage](const IterationInfo& i) {
      IterationInfo shifted = i;
      shifted.iteration += done.iterations;
      shifted.stage = stage;
      return o.progress(shifted);
    };
  };

  RigidOptions ro = o.rigid;
  ro.backend = o.backend;
  relay(ro.progress, "rigid");
  RegistrationResult rigid = register_rigid(X.points, Y.points, ro);
  Eigen::VectorXd cover;
  const double reach =
      o.coverage_mm > 0.0 ? o.coverage_mm : o.coverage_sigmas * std::sqrt(rigid.stats.sigma2);
  if (reach > 0.0 && rigid.stats.termination != Termination::cancelled) {
    // Which model points the data reach after a first alignment; then align again without the rest.
    cover = coverage(X.points, rigid.moved, reach, o.unexplored_weight);
    ro.centroid_weights = cover;
    relay(ro.progress, "rigid, weighted");  // unexplored points muted
    accumulate(done, rigid.stats);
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
  if (rigid.stats.termination == Termination::cancelled) {
    accumulate(rigid.stats, done);
    return rigid;
  }
  accumulate(done, rigid.stats);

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
  relay(no.progress, "nonrigid");
  RegistrationResult r = register_nonrigid(X.points, rigid.moved, no);
  std::vector<Stage> stages = rigid.transform.stages();
  stages.insert(stages.end(), r.transform.stages().begin(), r.transform.stages().end());
  r.transform = Transform(std::move(stages));
  accumulate(r.stats, done);
  r.stats.solver = "rigid+" + r.stats.solver;
  r.stats.seconds_total = detail::seconds_since(t0);
  return r;
}

}  // namespace vfreg::registration
