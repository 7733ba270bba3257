#pragma once
// Internal: the EM loop shared by rigid, affine and nonrigid CPD, and the input checks.

#include <functional>

#include "vfreg/geometry/transform.hpp"
#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration::detail {

// Both sets in the shared normalized frame (or as given when normalization is off).
struct Frame {
  geometry::Normalization normalization;  // identity (center 0, scale 1) when off
  Points X, Y;
};

// Throws RegistrationError for bad sets or options; `who` names the caller in messages.
void validate(const Points& X, const Points& Y, const CommonOptions& options, const char* who);
Frame make_frame(const Points& X, const Points& Y, bool normalize);
// Throws RegistrationError unless `normals` is empty or holds one finite normal per moving point.
void check_moving_normals(const Points& normals, Eigen::Index points, const char* who);
// σ² = Σ_mn |x_n − y_m|² / (3·M·N), in O(M + N).
double initial_sigma2(const Points& X, const Points& Y);
// The σ² EM starts from (normalized units): the options' σ² if given, else initial_sigma2.
double starting_sigma2(const Frame& frame, const CommonOptions& options);

// One M-step: from the E-step of data X, update TY and return the new σ². `regularizer` receives
// the motion field's penalty term of the objective (0 for rigid and affine).
using MStep =
    std::function<double(const Points& X, const EStepResult& e, Points& TY, double& regularizer)>;

// What EM carries from step to step (normalized frame).
struct EmState {
  Points TY;                // T(Y)
  double sigma2 = 1.0;      // σ²
  Eigen::VectorXd weights;  // per-centroid mixing weights a_m (mean 1); empty: uniform
                            // (set from options.centroid_weights on the set they fit)
};

// Runs EM from `state` until convergence, max_iterations, or σ² below stop_sigma2; adds to the
// iterations, timings and pairs already in stats and sets the termination and σ² (caller's units).
void run_em(const Frame& frame, const CommonOptions& options, const MStep& mstep, EmState& state,
            RegistrationStats& stats, double stop_sigma2 = 0.0);

// A model's M-step bound to one moving set, and how to carry its current state to another set.
struct Phase {
  MStep mstep;
  std::function<Points(const Points& Y)> carry;  // T(Y) from the parameters learned so far
};
using PhaseFactory = std::function<Phase(const Points& Y, bool coarse)>;

// Coarse to fine: while σ is large the mixture is smooth, so EM first runs on random subsets
// (options.coarse_points, then 4× as many, ...), each until σ is down to twice its spacing, and
// carries the result to the next; it finishes on the full sets. Small problems go straight to
// the full sets. TY ends as the last phase's T(Y).
void run_coarse_to_fine(const Frame& frame, const CommonOptions& options,
                        const PhaseFactory& factory, EmState& state, RegistrationStats& stats);

// The M-step's σ² with the centroids at T: Σ_mn P_mn·|x_n − t_m|² / (3·Σ P), from P1, Pt1, PX.
double residual_sigma2(const Points& X, const EStepResult& e, const Points& T);

// L_corr with the final TY and σ² (truncated like the E-step when σ is small).
Correspondences final_correspondences(const Frame& frame, const EmState& state,
                                      const CommonOptions& options);

double seconds_since(long long start_ns);
long long now_ns();

}  // namespace vfreg::registration::detail
