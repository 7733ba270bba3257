#pragma once
// DReg of the paper (section 4): the deformable registration vfreg uses for a-priori models and
// robot exploration data. Plain nonrigid CPD from a large σ² fits the surface but lets the model
// slide along it; here a rigid stage aligns first, and the nonrigid stage then starts from that
// alignment's σ² with its kernel width and regularization set in the caller's units.

#include "vfreg/geometry/types.hpp"
#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration {

using geometry::PointSet;

struct DeformableOptions {
  RigidOptions rigid;        // the pre-alignment stage
  double beta_mm = 20.0;     // width of the motion field's Gaussian, caller's units (mm)
  double lambda = 10.0;      // smoothness weight of the motion field
  double w = 0.1;            // outlier weight of the nonrigid stage
  int max_iterations = 100;  // nonrigid iterations at most
  double tolerance = 1e-6;   // nonrigid stop: relative change of the objective
  double regularization_sigma_mm = 4.0;  // the field's stiffness as if σ were at least this
  // Model points with no data within `coverage_sigmas` × the first rigid alignment's σ (or within
  // coverage_mm, when > 0) are unexplored: their mixing weight drops to `unexplored_weight`, so
  // they follow the field instead of being pulled onto the scan's edge. coverage_sigmas = 0 and
  // coverage_mm = 0: every model point weighs the same.
  double coverage_sigmas = 2.0;  // 1.5 before the point-to-plane pulls; 2.0 with them (RESULTS.md)
  double coverage_mm = 0.0;
  double unexplored_weight = 1e-3;
  // The second, coverage-weighted rigid pass starts from the first pass's pose (true) or again
  // from the model's (false, as landed); RESULTS.md "Phantom family" compares them.
  bool weighted_rigid_from_first = false;
  RigidPart rigid_part = RigidPart::rigid;  // the nonrigid stage re-estimates a free rigid part
  // Point-to-plane pull of the nonrigid stage where Y has normals (NonrigidOptions): the share of
  // each centroid's tangential pull kept. 1: isotropic CPD. 0 with β = 20 mm and coverage at 2σ
  // took the phantom's 5 mm bend from ε_o 0.77 to 0.43 mm (β = 40 isotropic chases nothing but
  // cannot bend enough; narrower isotropic fields chase the raster lines).
  double tangential_weight = 0.0;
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

// DReg's rigid stage alone: the alignment, and which model points the data reach (the weights
// of the unexplored ones). It depends on `rigid` and the coverage options only, so two nonrigid
// stages of other β, λ, … on the same X and Y may share one (fixture/update.cpp does).
struct RigidStart {
  RegistrationResult rigid;  // the last rigid pass (its transform: every pass, chained)
  Eigen::VectorXd cover;     // per model point: 1 or unexplored_weight; empty: all weigh the same
  RegistrationStats done;    // work of every rigid pass
  double seconds = 0.0;
};
RigidStart deformable_rigid_stage(const PointSet& X, const PointSet& Y,
                                  const DeformableOptions& options = {});
// The nonrigid stage from `start` (made by deformable_rigid_stage on the same X and Y).
RegistrationResult register_deformable(const PointSet& X, const PointSet& Y,
                                       const DeformableOptions& options, const RigidStart& start);

}  // namespace vfreg::registration
