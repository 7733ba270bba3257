#pragma once
// The fit check every result carries (issue 33): does the data single out the answer? Two ways it
// may not. Another pose explains the scan nearly as well (or better: the answer is a wrong local
// optimum) and moves the curve farther than the error a fixture may have; the global start's
// hypotheses, or a multistart made for the check alone, are the candidates, each compared as a
// rigid pose with the answer's rigid part under one truncated point-to-surface score
// (global_start.hpp). Or the answer explains the scan badly: too few of its points lie on the
// answer's surface, or they lie farther from it than the scan's own roughness explains.

#include <string>

#include "vfreg/api/fit_check.hpp"
#include "vfreg/registration/global_start.hpp"

namespace vfreg::registration {

struct FitCheckOptions {
  bool enabled = true;  // false: results stay unchecked
  // The candidates where the registration made none of its own (its global start off): a
  // multistart for the check alone, as global_start makes it, within a pose prior of 35 mm and
  // 45° (the families' offsets are drawn up to 20 mm and 30°): without it a look-alike flank
  // 30 mm away made a good version suspect and its estimate 20× its error (perf/RESULTS.md,
  // "Fit check").
  GlobalStartOptions hypotheses = [] {
    GlobalStartOptions o;
    o.method = GlobalStartMethod::multistart;
    o.max_offset_mm = 35.0;
    o.max_turn_deg = 45.0;
    return o;
  }();
  double inlier_mm = 3.0;  // a scan point farther than this from a surface is an outlier (mm)
  // A hypothesis moving the curve (RMS) more than this from the answer's is another answer (mm).
  double distinct_mm = 2.0;
  // Another answer whose score is within max(score_margin, score_ratio × the answer's score) of
  // the answer's, or better, makes it suspect (the score's units: 0 a perfect fit, 1 nothing
  // fitting). Relative, because a bent scan leaves every rigid pose a residual: on the phantom
  // families the answers' rigid scores are 0.1–0.3; on a rigid flank scan 0.001.
  double score_margin = 0.005;
  double score_ratio = 0.1;
  double min_inlier_fraction = 0.7;  // fewer of the scan's points on the answer's surface: suspect
  // A residual over this many times the scan's roughness (at least residual_floor_mm): suspect.
  double max_residual_ratio = 4.0;
  double residual_floor_mm = 0.25;
  // Where the verdict is suspect no sample of the answer's estimated error claims less (mm).
  double suspect_confidence_mm = 1.0;
};

// What the check compares. `answer`: the model as the result moved it (T(Y), one row per model
// point) with `answer_normals`: its surface, for the residual. The answer's rigid part is the
// rigid motion closest to it in least squares (Kabsch, over every model point: the leading rigid
// stages of a DReg result miss the nonrigid stage's own rigid part and a bending stage's
// tilt), scored like the hypotheses, on the model's own normals. `probe` (model frame): the
// points whose RMS shift measures how far a hypothesis moves the answer: the VF curve, or a
// subset of the model.
struct FitCheckInput {
  const PointSet* scan = nullptr;   // X
  const PointSet* model = nullptr;  // Y, model frame
  const Points* answer = nullptr;
  const Points* answer_normals = nullptr;
  const Points* probe = nullptr;
  const GlobalStart* hypotheses = nullptr;  // the registration's own, or null (made here)
  // The registration's own rigid optimum on this scan (its rigid stage: DReg's start, a rigid
  // result), the answer's rigid part; null: found here from `answer`. Measured on the phantom
  // families' partial scans, the rigid part of a bent nonrigid answer, refined, lies 2–3 mm from
  // its least-squares pose and any pose near it looks "distinct and better": 4 of 14 and 4 of 17
  // false alarms against 1 and 1 with the rigid stage's pose (perf/RESULTS.md, "Fit check").
  const geometry::Similarity* rigid_part = nullptr;
};

// What else the check found: the answer's rigid part and, for a suspect verdict on the runner-up
// ground, the credible alternatives as motions of the answer (A ∘ answer ≈ the hypothesis: apply
// them to anything the answer moved to see where the alternative would put it). Empty where the
// verdict is ok or suspect on residual and inliers alone.
struct FitCheckDetail {
  geometry::Similarity rigid_part;
  PoseHypothesis runner_up;                        // its pose and score, where it exists
  std::vector<geometry::Similarity> alternatives;  // every distinct hypothesis within the margin
};

// The check. A scan or model of fewer than 10 points is suspect (too few to judge). Throws
// RegistrationError for missing inputs, mismatched sizes or NaN/Inf in any of them.
api::FitCheck check_fit(const FitCheckInput& in, const FitCheckOptions& options = {},
                        FitCheckDetail* out = nullptr);

// The rigid part a transform begins with: its leading rigid stages composed (identity if none).
geometry::Similarity leading_rigid(const Transform& transform);

}  // namespace vfreg::registration
