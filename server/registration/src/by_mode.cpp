#include "vfreg/registration/by_mode.hpp"

#include <cmath>

#include "em.hpp"
#include "surface_score.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

// The fit check of `r` (T(Y) ≈ X) against `start`'s hypotheses or the check's own, a subset of
// the model standing for the curve.
void check_result(const PointSet& X, const PointSet& Y, const GlobalStart& start,
                  const geometry::Similarity* rigid_part, const FitCheckOptions& o,
                  RegistrationResult& r) {
  if (!o.enabled || r.stats.termination == Termination::cancelled || r.moved.rows() != Y.size())
    return;
  const Points answer_normals =
      r.moved.rows() >= 3 ? geometry::estimate_normals(r.moved) : Points::Zero(r.moved.rows(), 3);
  const Points probe = detail::even_rows(Y.points, 200);
  FitCheckInput in;
  in.scan = &X, in.model = &Y;
  in.answer = &r.moved, in.answer_normals = &answer_normals;
  in.probe = &probe;
  in.hypotheses = &start;
  in.rigid_part = rigid_part;
  const long long t0 = detail::now_ns();
  r.fit_check = check_fit(in, o);
  r.stats.seconds_total += detail::seconds_since(t0);
}

}  // namespace

void check(const ModeOptions& o) {
  auto bad = [](const std::string& what) {
    throw RegistrationError(RegistrationError::Kind::invalid_input, what);
  };
  if (!(o.w >= 0.0 && o.w < 1.0)) bad("w must be in [0, 1), got " + std::to_string(o.w));
  if (o.max_iterations < 1 || o.max_iterations > 100000)
    bad("max_iterations must be in [1, 100000], got " + std::to_string(o.max_iterations));
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
    bad("tolerance must be >= 0, got " + std::to_string(o.tolerance));
  if (!(o.beta_mm > 0.0) || !std::isfinite(o.beta_mm))
    bad("beta must be > 0 mm, got " + std::to_string(o.beta_mm));
  if (!(o.lambda > 0.0) || !std::isfinite(o.lambda))
    bad("lambda must be > 0, got " + std::to_string(o.lambda));
  if (o.rank < 0) bad("rank must be >= 0, got " + std::to_string(o.rank));
}

RegistrationResult register_by_mode(const PointSet& X, const PointSet& Y, const ModeOptions& a) {
  check(a);
  if (a.mode == Mode::nonrigid) {
    DeformableOptions o;
    o.w = a.w, o.beta_mm = a.beta_mm, o.lambda = a.lambda, o.max_iterations = a.max_iterations,
    o.tolerance = a.tolerance, o.solver = a.solver, o.rank = a.rank, o.backend = a.backend;
    o.rigid.w = a.w;
    o.rigid.backend = a.backend;
    o.progress = a.progress;
    o.global_start = a.global_start;
    const DeformableStart start = deformable_start(X, Y, o);
    RegistrationResult r = register_deformable(X, Y, o, start);
    const geometry::Similarity rigid_stage = leading_rigid(start.aligned.transform);
    check_result(X, Y, start.global, &rigid_stage, a.fit_check, r);
    return r;
  }
  CommonOptions c;
  c.w = a.w, c.max_iterations = a.max_iterations, c.tolerance = a.tolerance, c.backend = a.backend,
  c.progress = a.progress;
  if (a.mode == Mode::rigid) {
    RigidOptions o;
    static_cast<CommonOptions&>(o) = c;
    if (a.rigid_ending == RigidEnding::point_to_plane && Y.size() >= 3)
      o.moving_normals = Y.has_normals() ? Y.normals : geometry::estimate_normals(Y.points);
    const GlobalStart start = global_start(X, Y, a.global_start);
    RegistrationResult r = rigid_from_start(X.points, Y.points, o, start, a.global_start);
    r.stats.seconds_total += start.seconds;
    const geometry::Similarity pose = leading_rigid(r.transform);  // all of it
    check_result(X, Y, start, &pose, a.fit_check, r);
    return r;
  }
  AffineOptions o;
  static_cast<CommonOptions&>(o) = c;
  RegistrationResult r = register_affine(X.points, Y.points, o);
  check_result(X, Y, GlobalStart{}, nullptr, a.fit_check, r);
  return r;
}

}  // namespace vfreg::registration
