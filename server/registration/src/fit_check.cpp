// The fit check (fit_check.hpp): the answer's residual and inliers on its own surface, the scan's
// roughness, and the best hypothesis distinct from the answer, all under the global start's score.

#include "vfreg/registration/fit_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>

#include "feature_ransac.hpp"
#include "surface_score.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

using geometry::Similarity;

[[noreturn]] void bad(const std::string& what) {
  throw RegistrationError(RegistrationError::Kind::invalid_input, "check_fit: " + what);
}

// The median RMS of the scan about its local planes (12 neighbours), over a few hundred points.
double roughness(const Points& x) {
  const geometry::KdTree tree(x);
  std::vector<double> rms;
  const Eigen::Index step = std::max<Eigen::Index>(1, x.rows() / 500);
  for (Eigen::Index i = 0; i < x.rows(); i += step) {
    const auto nb = tree.knn(x.row(i).transpose(), 12);
    if (nb.size() >= 6) rms.push_back(geometry::fit_plane(x, nb).rms);
  }
  if (rms.empty()) return 0.0;
  std::nth_element(rms.begin(), rms.begin() + static_cast<std::ptrdiff_t>(rms.size() / 2),
                   rms.end());
  return rms[rms.size() / 2];
}

double rms_apart(const Points& a, const Points& b) {
  return a.rows() ? std::sqrt((a - b).rowwise().squaredNorm().mean()) : 0.0;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void check_input(const FitCheckInput& in) {
  if (!in.scan || !in.model || !in.answer || !in.answer_normals || !in.probe)
    bad("every input but the hypotheses is needed");
  const Eigen::Index m = in.model->size();
  for (const auto& [p, name] :
       {std::pair{in.answer, "answer"}, std::pair{in.answer_normals, "answer_normals"}})
    if (p->rows() != m || p->cols() != 3)
      bad(std::string(name) + " has " + std::to_string(p->rows()) + " rows for a model of " +
          std::to_string(m));
  if (in.probe->rows() == 0) bad("an empty probe");
  if (in.rigid_part && !(in.rigid_part->R.allFinite() && in.rigid_part->t.allFinite()))
    bad("a NaN or infinite rigid part");
  for (const auto& [p, name] :
       {std::pair{&in.scan->points, "scan"}, std::pair{&in.model->points, "model"},
        std::pair{in.answer, "answer"}, std::pair{in.answer_normals, "answer_normals"},
        std::pair{in.probe, "probe"}})
    for (Eigen::Index i = 0; i < p->rows(); ++i)
      if (!p->row(i).allFinite())
        bad(std::string(name) + " has a NaN or infinite value at row " + std::to_string(i));
  if (in.model->has_normals() && (in.model->normals.rows() != m || !in.model->normals.allFinite()))
    bad("the model's normals are not one finite normal per point");
}

}  // namespace

Similarity leading_rigid(const Transform& t) {
  Similarity s;
  for (const Stage& stage : t.stages()) {
    const auto* r = std::get_if<RigidStage>(&stage);
    if (!r) break;
    s = r->similarity.compose(s);
  }
  return s;
}

api::FitCheck check_fit(const FitCheckInput& in, const FitCheckOptions& o, FitCheckDetail* out) {
  check_input(in);
  api::FitCheck f;
  if (!o.enabled) return f;
  if (in.scan->size() < 10 || in.model->size() < 10) {
    f.verdict = api::FitVerdict::suspect;
    f.reason = "too few points to judge the fit: " + std::to_string(in.scan->size()) +
               " in the scan and " + std::to_string(in.model->size()) +
               " in the model (at least 10 each)";
    return f;
  }
  const Points xs = detail::even_rows(in.scan->points, o.hypotheses.score_points);
  const PoseHypothesis answer =
      detail::SurfaceScore(*in.answer, *in.answer_normals, xs, o.inlier_mm).score(Similarity{});
  f.residual_mm = answer.residual_mm;
  f.inlier_fraction = answer.inlier_fraction;
  f.roughness_mm = roughness(in.scan->points);

  // The candidates within the prior, all scored here under one scorer on the model's own normals
  // (the registration's own were scored on its subsets), against the answer's rigid part.
  GlobalStartOptions ho = o.hypotheses;  // made and refined under the check's own truncation
  ho.inlier_mm = o.inlier_mm;
  GlobalStart made;
  const GlobalStart* gs = in.hypotheses;
  if (!gs || gs->hypotheses.empty()) {
    made = global_start(*in.scan, *in.model, ho);
    gs = &made;
  }
  const Points yn =
      in.model->has_normals() ? in.model->normals : geometry::estimate_normals(in.model->points);
  const detail::SurfaceScore scorer(in.model->points, yn, xs, o.inlier_mm);
  FitCheckDetail d;
  // The answer's rigid part: the rigid optimum the registration found (its rigid stage), or for a
  // result without one the rigid motion closest to it (Kabsch) refined as the hypotheses were (a
  // least-squares pose of a deformed answer is no optimum of the score). Where that refinement
  // leaves the answer's neighbourhood (distinct_mm) the answer's pose stands as it is and where the
  // refinement went is one more candidate.
  std::vector<PoseHypothesis> candidates =
      within_prior(gs->hypotheses, geometry::centroid(in.model->points), o.hypotheses);
  if (in.rigid_part) {
    d.rigid_part = *in.rigid_part;
  } else {
    const Similarity least_squares = detail::kabsch(in.model->points, *in.answer);
    const Similarity refined = refine_pose(*in.scan, *in.model, least_squares, ho);
    const bool stays =
        rms_apart(refined.apply(*in.probe), least_squares.apply(*in.probe)) <= o.distinct_mm;
    d.rigid_part = stays ? refined : least_squares;
    if (!stays) candidates.push_back(PoseHypothesis{refined});
  }
  const double rigid_score = scorer.score(d.rigid_part).score;
  const Points rigid_probe = d.rigid_part.apply(*in.probe);
  const double margin = std::max(o.score_margin, o.score_ratio * rigid_score);
  bool have_runner = false;
  std::vector<Similarity> credible;
  for (const PoseHypothesis& h : candidates) {
    const double shift = rms_apart(h.pose.apply(*in.probe), rigid_probe);
    if (!(shift > o.distinct_mm)) continue;
    const PoseHypothesis scored = scorer.score(h.pose);
    if (scored.score - rigid_score < margin)
      credible.push_back(h.pose.compose(d.rigid_part.inverse()));
    if (!have_runner || scored.score < d.runner_up.score) {
      have_runner = true;
      d.runner_up = scored;
      f.runner_up = {scored.score - rigid_score, shift};
    }
  }

  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (!credible.empty()) {
    add(std::string("a pose that moves the curve ") + fixed(f.runner_up.curve_shift_mm, 1) +
        " mm explains the scan " + (f.runner_up.score_gap < 0.0 ? "better" : "nearly as well") +
        " (score " + fixed(d.runner_up.score, 3) + " against " + fixed(rigid_score, 3) + ")" +
        (credible.size() > 1
             ? ", and " + std::to_string(credible.size() - 1) + " more within the margin"
             : ""));
    d.alternatives = std::move(credible);
  }
  if (f.inlier_fraction < o.min_inlier_fraction) {
    add("only " + fixed(100.0 * f.inlier_fraction, 0) + " % of the scan lies within " +
        fixed(o.inlier_mm, 1) + " mm of the answer's surface (at least " +
        fixed(100.0 * o.min_inlier_fraction, 0) + " %)");
  }
  const double allowed = o.max_residual_ratio * std::max(f.roughness_mm, o.residual_floor_mm);
  if (f.residual_mm > allowed) {
    add("the scan lies " + fixed(f.residual_mm, 2) +
        " mm (RMS) from the answer's surface, more than " + fixed(allowed, 2) +
        " mm for a roughness of " + fixed(f.roughness_mm, 2) + " mm");
  }
  f.verdict = why.empty() ? api::FitVerdict::ok : api::FitVerdict::suspect;
  f.reason = why;
  if (out) *out = std::move(d);
  return f;
}

}  // namespace vfreg::registration
