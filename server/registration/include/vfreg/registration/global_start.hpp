#pragma once
// A global start for DReg (issue 33): pose hypotheses of the model on the scan, each refined by a
// short rigid CPD from a coarse σ and scored by a truncated point-to-surface residual of the scan
// against the moved model, which a slide along the surface does not improve. Rigid CPD from the
// model's own pose starts at a σ as wide as the sets, where a scan of one flank pulls the model's
// centroid onto its own: on a partial scan moved 10–20 mm it settles in a wrong basin.
//
// Two ways to make the hypotheses: a grid of rotations × the scan's centroid put on a few anchor
// points of the model (multistart), or FPFH feature matches (Rusu et al. 2009) with RANSAC
// (features). The hypotheses are kept, distinct and best first, for the fit check's runner-up.

#include <string>
#include <vector>

#include "vfreg/geometry/transform.hpp"
#include "vfreg/geometry/types.hpp"
#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration {

using geometry::PointSet;

enum class GlobalStartMethod {
  none,        // DReg's rigid stage from the model's own pose, as published
  multistart,  // rotation grid × anchor offsets
  features,    // FPFH matches + RANSAC
};
const char* to_string(GlobalStartMethod method);
// "none", "multistart", "features"; throws std::invalid_argument otherwise.
GlobalStartMethod parse_global_start(const std::string& name);

struct GlobalStartOptions {
  GlobalStartMethod method = GlobalStartMethod::none;
  // multistart: turns of max_rotation_deg·k / rotation_rings (k = 1 … rings) about 12 axes (an
  // icosahedron's vertices), and none; each with the scan's centroid put on the model's centroid
  // and on `anchors` farthest-point samples of the model.
  double max_rotation_deg = 30.0;  // degrees, in [0, 180]
  int rotation_rings = 2;
  int anchors = 8;
  // features: FPFH on both sets cut to one point per voxel, matched to the nearest descriptor,
  // RANSAC over triples of matches.
  double voxel_mm = 2.5;            // mm
  double feature_radius_mm = 10.0;  // FPFH neighbourhood, mm
  int ransac_iterations = 20000;
  double ransac_inlier_mm = 4.0;  // a match agrees with a pose within this distance, mm
  int feature_poses = 12;         // best RANSAC poses (by agreeing matches) refined
  // Every hypothesis: screened by a short CPD on few points, the best distinct ones refined.
  Eigen::Index screen_points = 250;  // points of each set in the screening CPD (0: all)
  int screen_iterations = 15;
  Eigen::Index refine_points = 1000;  // points of each set in the refining CPD (0: all)
  int refine_iterations = 40;
  int refined = 8;               // distinct screened hypotheses refined
  double coarse_sigma_mm = 8.0;  // σ both CPDs start from, mm
  double inlier_mm = 3.0;  // a scan point farther than this from the moved model's surface scores
                           // as an outlier (the residual's truncation), mm
  Eigen::Index score_points = 2000;  // scan points the score is taken over (an even subset; 0: all)
  double distinct_mm = 3.0;  // hypotheses moving the model less than this apart (RMS, mm) are one
  int keep = 8;              // distinct hypotheses returned
  // σ DReg's rigid stage starts from after a global start (mm): the hypothesis' basin, not the
  // sets' extent, from which the partial scan's pull would start over. 0: as without one.
  double start_sigma_mm = 3.0;
  // A pose prior: hypotheses that move the model's centroid farther than max_offset_mm, or turn it
  // by more than max_turn_deg, are dropped (how far the tissue can have moved since the model was
  // registered; a look-alike flank 30–65 mm away otherwise wins on a partial scan). 0: no bound.
  double max_offset_mm = 0.0;
  double max_turn_deg = 0.0;
  Backend backend = Backend::tbb;  // hypotheses in parallel (tbb) or in turn (serial)
  unsigned seed = 1;
};

struct PoseHypothesis {
  geometry::Similarity pose;  // model frame → scan frame (rigid)
  // Mean over the scored scan points of min(d², inlier²) / inlier², d the distance to the moved
  // model's surface: 0 for a perfect fit, 1 where nothing fits. Lower is better.
  double score = 1.0;
  double inlier_fraction = 0.0;  // scored scan points within inlier_mm
  double residual_mm = 0.0;      // RMS distance of those
};

struct GlobalStart {
  std::vector<PoseHypothesis> hypotheses;  // distinct, best first; empty for method none
  int screened = 0;                        // hypotheses made and screened
  double seconds = 0.0;
};

// Hypotheses for T with T(Y) ≈ X, X the scan (any part of the model), Y the model (normals used
// where it has them, else estimated). Method none: no hypotheses, nothing checked. Otherwise throws
// RegistrationError for an empty set, NaN/Inf, fewer than 10 points in either set, or a field of
// `options` out of range (the message names it).
GlobalStart global_start(const PointSet& X, const PointSet& Y, const GlobalStartOptions& options);

// Rigid CPD (register_rigid with `options`) from the best hypothesis of `start`, its σ² from
// start_sigma_mm where that is > 0, the hypothesis' pose the result's first stage; from Y's own
// pose, as register_rigid, where `start` has no hypotheses.
RegistrationResult rigid_from_start(const Points& X, const Points& Y, RigidOptions options,
                                    const GlobalStart& start,
                                    const GlobalStartOptions& start_options);

// The hypotheses within `options`' pose prior (max_offset_mm, max_turn_deg; 0: no bound) about
// `centroid` (the model's): those moving it farther or turning it more are dropped.
std::vector<PoseHypothesis> within_prior(std::vector<PoseHypothesis> hypotheses,
                                         const geometry::Vec3& centroid,
                                         const GlobalStartOptions& options);

// One pose refined as the hypotheses are: a short rigid CPD from the coarse σ, point to plane, on
// refine_points of each set, refine_iterations at most. The fit check refines the answer's rigid
// part so, to compare it with the hypotheses as an equal. Throws as global_start does.
geometry::Similarity refine_pose(const PointSet& X, const PointSet& Y,
                                 const geometry::Similarity& pose,
                                 const GlobalStartOptions& options);

// The score of one pose (the hypotheses' measure), for the fit check and tests.
PoseHypothesis score_pose(const PointSet& X, const PointSet& Y, const geometry::Similarity& pose,
                          const GlobalStartOptions& options = {});

}  // namespace vfreg::registration
