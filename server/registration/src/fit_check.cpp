// The fit check (fit_check.hpp): the answer's residual and inliers on its own surface, the scan's
// roughness, and the best hypothesis distinct from the answer, all under the global start's score.

#include "vfreg/registration/fit_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>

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
  if (!in.scan || !in.model || !in.answer || !in.answer_normals || !in.rigid || !in.rigid_normals ||
      !in.probe || !in.rigid_probe)
    bad("every input but the hypotheses is needed");
  if (in.scan->size() < 10 || in.model->size() < 10)
    bad("a scan and a model of at least 10 points each, got " + std::to_string(in.scan->size()) +
        " and " + std::to_string(in.model->size()));
  const Eigen::Index m = in.model->size();
  for (const auto& [p, name] :
       {std::pair{in.answer, "answer"}, std::pair{in.answer_normals, "answer_normals"},
        std::pair{in.rigid, "rigid"}, std::pair{in.rigid_normals, "rigid_normals"}})
    if (p->rows() != m || p->cols() != 3)
      bad(std::string(name) + " has " + std::to_string(p->rows()) + " rows for a model of " +
          std::to_string(m));
  if (in.probe->rows() != in.rigid_probe->rows() || in.probe->rows() == 0)
    bad("probe and rigid_probe of the same (non-zero) size, got " +
        std::to_string(in.probe->rows()) + " and " + std::to_string(in.rigid_probe->rows()));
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

api::FitCheck check_fit(const FitCheckInput& in, const FitCheckOptions& o,
                        PoseHypothesis* runner_out) {
  check_input(in);
  api::FitCheck f;
  if (!o.enabled) return f;
  const Points xs = detail::even_rows(in.scan->points, o.hypotheses.score_points);
  const PoseHypothesis answer =
      detail::SurfaceScore(*in.answer, *in.answer_normals, xs, o.inlier_mm).score(Similarity{});
  f.residual_mm = answer.residual_mm;
  f.inlier_fraction = answer.inlier_fraction;
  f.roughness_mm = roughness(in.scan->points);

  // The candidates, all scored here under one scorer (the registration's own were scored on
  // its subsets), against the answer's rigid part.
  GlobalStart made;
  const GlobalStart* gs = in.hypotheses;
  if (!gs || gs->hypotheses.empty()) {
    GlobalStartOptions ho = o.hypotheses;
    ho.inlier_mm = o.inlier_mm;
    made = global_start(*in.scan, *in.model, ho);
    gs = &made;
  }
  const Points yn =
      in.model->has_normals() ? in.model->normals : geometry::estimate_normals(in.model->points);
  const detail::SurfaceScore model_scorer(in.model->points, yn, xs, o.inlier_mm);
  const double rigid_score =
      detail::SurfaceScore(*in.rigid, *in.rigid_normals, xs, o.inlier_mm).score(Similarity{}).score;
  PoseHypothesis runner;
  for (const PoseHypothesis& h : gs->hypotheses) {
    const double shift = rms_apart(h.pose.apply(*in.probe), *in.rigid_probe);
    if (!(shift > o.distinct_mm)) continue;
    const PoseHypothesis scored = model_scorer.score(h.pose);
    if (!f.runner_up.exists() || scored.score < runner.score) {
      runner = scored;
      f.runner_up = {scored.score - rigid_score, shift};
    }
  }
  if (runner_out) *runner_out = runner;

  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (f.runner_up.exists() &&
      f.runner_up.score_gap < std::max(o.score_margin, o.score_ratio * rigid_score)) {
    add(std::string("a pose that moves the curve ") + fixed(f.runner_up.curve_shift_mm, 1) +
        " mm explains the scan " + (f.runner_up.score_gap < 0.0 ? "better" : "nearly as well") +
        " (score " + fixed(runner.score, 3) + " against " + fixed(rigid_score, 3) + ")");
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
  return f;
}

}  // namespace vfreg::registration
