#include "vfreg/registration/deformable.hpp"

#include "em.hpp"
#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {

RegistrationResult register_deformable(const PointSet& X, const PointSet& Y, const DeformableOptions& o) {
  const long long t0 = detail::now_ns();
  if (!(o.beta_mm > 0.0)) throw RegistrationError(RegistrationError::Kind::invalid_input, "register_deformable: beta_mm must be > 0");
  RigidOptions ro = o.rigid;
  ro.backend = o.backend;
  int offset = 0;
  if (o.progress) ro.progress = [&](const IterationInfo& i) { return o.progress(i); };
  RegistrationResult rigid = register_rigid(X.points, Y.points, ro);
  offset = rigid.stats.iterations;
  if (rigid.stats.termination == Termination::cancelled) return rigid;
  Eigen::VectorXd cover;
  if (o.coverage_mm > 0.0) {
    // Which model points the data reaches, after the first alignment; then align again with them.
    const geometry::KdTree data(X.points);
    cover.setConstant(Y.size(), o.unexplored_weight);
    for (Eigen::Index m = 0; m < Y.size(); ++m) {
      if (data.nearest(rigid.moved.row(m).transpose()).distance2 < o.coverage_mm * o.coverage_mm) cover[m] = 1.0;
    }
    ro.centroid_weights = cover;
    RegistrationResult again = register_rigid(X.points, Y.points, ro);
    again.stats.iterations += rigid.stats.iterations;
    rigid = std::move(again);
    offset = rigid.stats.iterations;
    if (rigid.stats.termination == Termination::cancelled) return rigid;
  }

  const detail::Frame frame = detail::make_frame(X.points, rigid.moved, true);
  NonrigidOptions no;
  no.backend = o.backend;
  no.w = o.w;
  no.max_iterations = o.max_iterations;
  no.tolerance = o.tolerance;
  no.solver = o.solver;
  no.beta = o.beta_mm / frame.normalization.scale;
  no.lambda = o.lambda;
  no.sigma2 = o.start_sigma2_factor * rigid.stats.sigma2;
  no.sigma2_floor = o.sigma_floor_mm * o.sigma_floor_mm;
  no.adapt_weights = o.adapt_weights;
  no.centroid_weights = cover;
  no.rigid_part = o.rigid_part;
  no.regularization_sigma2 = o.regularization_sigma_mm * o.regularization_sigma_mm;
  if (o.progress) {
    no.progress = [&](const IterationInfo& i) {
      IterationInfo shifted = i;
      shifted.iteration += offset;
      return o.progress(shifted);
    };
  }
  RegistrationResult r = register_nonrigid(X.points, rigid.moved, no);
  std::vector<Stage> stages = rigid.transform.stages();
  stages.insert(stages.end(), r.transform.stages().begin(), r.transform.stages().end());
  r.transform = Transform(std::move(stages));
  r.stats.iterations += rigid.stats.iterations;
  r.stats.seconds_estep += rigid.stats.seconds_estep;
  r.stats.seconds_mstep += rigid.stats.seconds_mstep;
  r.stats.seconds_setup += rigid.stats.seconds_setup;
  r.stats.pairs += rigid.stats.pairs;
  r.stats.solver = "rigid+" + r.stats.solver;
  r.stats.seconds_total = detail::seconds_since(t0);
  return r;
}

}  // namespace vfreg::registration
