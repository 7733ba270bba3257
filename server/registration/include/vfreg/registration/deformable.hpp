#pragma once
// DReg of the paper (section 4): the deformable registration vfreg uses for a-priori models and
// robot exploration data. Plain nonrigid CPD from a large σ² fits the surface but lets the model
// slide along it; here a rigid stage aligns first, and the nonrigid stage then starts from that
// alignment's σ² with its kernel width and regularization set in the caller's units.
// Between the two, on a patch of tissue (not a closed organ), an optional bending stage fits the
// patch's low-order out-of-plane bending (a droop, a twist) together with its pose: a surface's
// shape cannot tell a bend from a tilt plus a slide along it, and a rigid fit of bent tissue takes
// the tilt and the slide (docs/accuracy-investigation.md, "Phantom family, third part").

#include <optional>

#include "vfreg/geometry/types.hpp"
#include "vfreg/registration/global_start.hpp"
#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration {

using geometry::PointSet;

struct DeformableOptions {
  // Pose hypotheses searched before the rigid stage, which then starts from the best, point to
  // plane (global_start.hpp; issue 33). Off (none) by default, as measured by perf/global_start on
  // the families' partial scans (2026-12-22): multistart put 3 of 24 tuning members over 5 mm
  // covered RMS against none's 4, but 6 of 24 held out against 5, and on the closed blob's flank
  // scans it mends 3 of the rigid mode's 6 failures while DReg, fine on all 12 without it, fails 3.
  // Those 6 were the rigid mode ending point to plane; ending point to point (the default,
  // ModeOptions::rigid_ending) it fails none of the 12 without a start and 3 with multistart.
  GlobalStartOptions global_start;
  // A warm start (issue 29: updates while scanning): the rigid stage starts from this pose
  // (model → scan frame) at σ = warm_sigma_mm instead of searching, as from a global start's one
  // hypothesis; a previous batch's result. No global start runs where it is set.
  std::optional<geometry::Similarity> warm_pose;
  double warm_sigma_mm = 3.0;  // mm, > 0
  RigidOptions rigid;          // the pre-alignment stage
  double beta_mm = 20.0;       // width of the motion field's Gaussian, caller's units (mm)
  double lambda = 10.0;        // smoothness weight of the motion field
  double w = 0.1;              // outlier weight of the nonrigid stage
  int max_iterations = 100;    // nonrigid iterations at most
  double tolerance = 1e-6;     // nonrigid stop: relative change of the objective
  double regularization_sigma_mm = 4.0;  // the field's stiffness as if σ were at least this
  // Model points with no data within `coverage_sigmas` × the first rigid alignment's σ (or within
  // coverage_mm, when > 0) are unexplored: their mixing weight drops to `unexplored_weight`, so
  // they follow the field instead of being pulled onto the scan's edge. coverage_sigmas = 0 and
  // coverage_mm = 0: every model point weighs the same.
  double coverage_sigmas = 2.0;  // 1.5 before the point-to-plane pulls; 2.0 with them (RESULTS.md)
  double coverage_mm = 0.0;
  double unexplored_weight = 1e-3;
  // The second, coverage-weighted rigid pass starts from the first pass's pose (true) or again
  // from the model's (false, as landed); docs/accuracy-investigation.md, first part, compares them.
  bool weighted_rigid_from_first = false;
  // The free rigid part of the first nonrigid stage: the bending stage's where one runs, else the
  // nonrigid stage's.
  RigidPart rigid_part = RigidPart::rigid;
  // Point-to-plane pull of the nonrigid stage where Y has normals (NonrigidOptions): the share of
  // each centroid's tangential pull kept. 1: isotropic CPD. 0 with β = 20 mm and coverage at 2σ
  // took the phantom's 5 mm bend from ε_o 0.77 to 0.43 mm (β = 40 isotropic chases nothing but
  // cannot bend enough; narrower isotropic fields chase the raster lines).
  double tangential_weight = 0.0;
  // The bending stage: a field this wide (mm; 0: no bending stage), this weakly regularized, whose
  // pulls keep only their part along the patch's mean normal (a plate bends out of its plane),
  // with a free rigid part. The nonrigid stage after it has no rigid part of its own. It runs only
  // on a patch: the model's normals (weighted by coverage) must average at least
  // `bend_min_flatness` long (a hemisphere's average 1/2, a closed surface's about 0).
  // Off by default: β 200 mm, λ 0.1 took the phantom family's held-out median ε_o from 0.80 to
  // 0.64 mm, but perf/table1's 5 mm row from 0.43 to 0.62 mm, where a local push tilts the pose
  // the nonrigid stage can no longer correct (docs/accuracy-investigation.md, third part). The
  // fixture update's wide run uses it (fixture::UpdateOptions::wide_bend_beta_mm).
  double bend_beta_mm = 0.0;
  double bend_lambda = 0.1;
  double bend_min_flatness = 0.5;
  NonrigidSolver solver = NonrigidSolver::automatic;
  int rank = 0;  // low-rank K; 0: automatic
  Backend backend = Backend::tbb;
  ProgressCallback progress;  // both stages, iterations numbered on
};

// T with T(Y) ≈ X as a rigid stage followed by a nonrigid one. Y's normals are estimated from
// its points (geometry/normals.hpp) where it has none; X's are not used. Throws
// RegistrationError for bad input, like register_nonrigid.
RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& options = {});

// DReg's alignment before its nonrigid stage: the rigid stage, the bending stage where it runs,
// and which model points the data reach (the weights of the unexplored ones). It depends on
// `rigid`, the coverage and the bending options only, so two nonrigid stages of other β, λ, … on
// the same X and Y may share one (fixture/update.cpp does).
struct DeformableStart {
  RegistrationResult aligned;  // the last pass (its transform: every pass, chained)
  Eigen::VectorXd cover;       // per model point: 1 or unexplored_weight; empty: all weigh the same
  RegistrationStats done;      // work of every pass
  bool bent = false;           // the bending stage ran (the nonrigid stage then has no rigid part)
  GlobalStart global;          // the global start's hypotheses (none where it did not run)
  // Y's normals where `aligned` put it (its own turned by the rigid stages, or estimated from the
  // moved points for a bare model), found once for every stage that starts here; empty for a
  // cancelled start or fewer than 3 points.
  Points normals;
  double seconds = 0.0;
};
DeformableStart deformable_start(const PointSet& X, const PointSet& Y,
                                 const DeformableOptions& options = {});
// The bending stage on a start made without one (deformable_start with bend_beta_mm 0): the start
// deformable_start makes with `options`' bending stage, sharing the rigid stage's work. Returns
// `start` as it is where the stage does not run (bend_beta_mm 0, already bent, cancelled, a closed
// surface). fixture/update.cpp bends the second field's start so.
DeformableStart bend_start(const PointSet& X, const PointSet& Y, const DeformableOptions& options,
                           DeformableStart start);

// The start's rigid pose refined as a rigid fit of undeformed tissue: its rigid stage again,
// from its pose, σ² and coverage weights, with point-to-plane M-steps (RigidOptions::
// moving_normals: Y's normals, or normals estimated from the moved points, as the nonrigid stage
// takes them). CPD's point-to-point pulls hold a sparse scan's lines to wherever the model's
// samples lie, and on smooth tissue that pins the pose along the surface by up to a millimetre
// even where nothing deformed (docs/accuracy-investigation.md, ninth part). The result's transform
// chains the start's; its stats are the refinement's with the start's last pass's work added.
// Returns the start's alignment as it is for a bent or cancelled start, or one cancelled here.
// fixture/update.cpp uses it for the version where the field does not pay.
RegistrationResult refine_rigid_start(const PointSet& X, const PointSet& Y,
                                      const DeformableOptions& options,
                                      const DeformableStart& start);

// The nonrigid stage from `start` (made by deformable_start on the same X and Y).
RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& options,
                                       const DeformableStart& start);

}  // namespace vfreg::registration
