// The global start (issue 33): hypotheses made (a grid, or feature matches), screened by a short
// rigid CPD from a coarse σ on few points, the best distinct ones refined on more, all scored by
// the truncated point-to-surface residual (surface_score.hpp).

#include "vfreg/registration/global_start.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "em.hpp"
#include "feature_ransac.hpp"
#include "for_each_range.hpp"
#include "surface_score.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

using geometry::Similarity;
using geometry::Vec3;

[[noreturn]] void bad(const std::string& what) {
  throw RegistrationError(RegistrationError::Kind::invalid_input, "global_start: " + what);
}

void check(const PointSet& X, const PointSet& Y, const GlobalStartOptions& o) {
  for (const auto& [set, name] : {std::pair{&X, "scan (X)"}, std::pair{&Y, "model (Y)"}}) {
    if (set->size() < 10)
      bad(std::string("the ") + name + " set has " + std::to_string(set->size()) +
          " points (at least 10)");
    for (Eigen::Index i = 0; i < set->size(); ++i)
      if (!set->points.row(i).allFinite())
        bad(std::string("the ") + name + " set has a NaN or infinite coordinate at row " +
            std::to_string(i));
    if (set->has_normals() && (set->normals.rows() != set->size() || !set->normals.allFinite()))
      bad(std::string("the ") + name + " set's normals are not one finite normal per point");
  }
  // Every field, named with its value, whatever the method (a bad one would bite when it changes).
  auto positive = [](const char* field, double v) {
    if (!(v > 0.0 && std::isfinite(v)))
      bad(std::string(field) + " must be finite and > 0, got " + std::to_string(v));
  };
  auto at_least = [](const char* field, long long v, long long low) {
    if (v < low)
      bad(std::string(field) + " must be >= " + std::to_string(low) + ", got " + std::to_string(v));
  };
  if (o.method != GlobalStartMethod::none && o.method != GlobalStartMethod::multistart &&
      o.method != GlobalStartMethod::features)
    bad("method must be none, multistart or features");
  if (!(o.max_rotation_deg >= 0.0 && o.max_rotation_deg <= 180.0))
    bad("max_rotation_deg must be in [0, 180], got " + std::to_string(o.max_rotation_deg));
  at_least("rotation_rings", o.rotation_rings, 0);
  at_least("anchors", o.anchors, 0);
  positive("voxel_mm", o.voxel_mm);
  positive("feature_radius_mm", o.feature_radius_mm);
  at_least("ransac_iterations", o.ransac_iterations, 1);
  positive("ransac_inlier_mm", o.ransac_inlier_mm);
  at_least("feature_poses", o.feature_poses, 1);
  at_least("screen_points", o.screen_points, 0);  // 0: all
  at_least("screen_iterations", o.screen_iterations, 1);
  at_least("refine_points", o.refine_points, 0);  // 0: all
  at_least("refine_iterations", o.refine_iterations, 1);
  at_least("refined", o.refined, 1);
  positive("coarse_sigma_mm", o.coarse_sigma_mm);
  positive("inlier_mm", o.inlier_mm);
  at_least("score_points", o.score_points, 0);  // 0: all
  positive("distinct_mm", o.distinct_mm);
  at_least("keep", o.keep, 1);
  if (!(o.max_offset_mm >= 0.0 && std::isfinite(o.max_offset_mm)))
    bad("max_offset_mm must be finite and >= 0 (0: no bound), got " +
        std::to_string(o.max_offset_mm));
  if (!(o.max_turn_deg >= 0.0 && o.max_turn_deg <= 180.0))
    bad("max_turn_deg must be in [0, 180] (0: no bound), got " + std::to_string(o.max_turn_deg));
  if (!(o.start_sigma_mm >= 0.0 && std::isfinite(o.start_sigma_mm)))
    bad("start_sigma_mm must be finite and >= 0 (0: as without a start), got " +
        std::to_string(o.start_sigma_mm));
  if (o.backend != Backend::serial && o.backend != Backend::tbb)
    bad("backend must be serial or tbb");
}

Points normals_of(const PointSet& s) {
  return s.has_normals() ? s.normals : geometry::estimate_normals(s.points);
}

// `count` farthest-point samples of `p`, the first the farthest from its centroid.
std::vector<Vec3> farthest_points(const Points& p, int count) {
  std::vector<Vec3> out;
  if (count <= 0) return out;
  const Vec3 c = geometry::centroid(p);
  Eigen::VectorXd d = (p.rowwise() - c.transpose()).rowwise().squaredNorm();
  for (int k = 0; k < count; ++k) {
    Eigen::Index i;
    d.maxCoeff(&i);
    out.emplace_back(p.row(i).transpose());
    d = d.cwiseMin((p.rowwise() - p.row(i)).rowwise().squaredNorm());
  }
  return out;
}

// The model's own pose, and the rotation grid × the scan's centroid on each anchor.
std::vector<Similarity> grid_poses(const Points& X, const Points& Y, const GlobalStartOptions& o) {
  const double phi = std::numbers::phi;
  std::vector<Vec3> axes;  // an icosahedron's 12 vertices
  for (const double a : {-1.0, 1.0})
    for (const double b : {-phi, phi}) axes.insert(axes.end(), {{0, a, b}, {a, b, 0}, {b, 0, a}});
  std::vector<geometry::Mat3> turns{geometry::Mat3::Identity()};
  for (int k = 1; k <= o.rotation_rings; ++k)
    for (const Vec3& a : axes)
      turns.push_back(geometry::rotation_about(
          a, o.max_rotation_deg * k / o.rotation_rings * std::numbers::pi / 180));
  std::vector<Vec3> anchors = farthest_points(Y, o.anchors);
  anchors.insert(anchors.begin(), geometry::centroid(Y));
  const Vec3 cx = geometry::centroid(X);
  std::vector<Similarity> out{Similarity{}};  // the model's own pose, as without a start
  for (const geometry::Mat3& R : turns)
    for (const Vec3& a : anchors) {
      Similarity s;
      s.R = R;
      s.t = cx - R * a;
      out.push_back(s);
    }
  return out;
}

// Rigid CPD from `pose` at the coarse σ, on the given subsets: the pose it ends at.
// Point-to-plane M-steps (RigidOptions::moving_normals, `yn`): point-to-point ones let the scan's
// edge pull the unexplored model along a flank.
Similarity refine(const Points& xs, const Points& ys, const Points& yn, const Similarity& pose,
                  int iterations, const GlobalStartOptions& o) {
  RigidOptions ro;
  ro.moving_normals = pose.apply_to_normals(yn);
  ro.sigma2 = o.coarse_sigma_mm * o.coarse_sigma_mm;
  ro.max_iterations = iterations;
  ro.tolerance = 1e-5;
  ro.coarse_points = 0;
  ro.backend = Backend::serial;  // the hypotheses are the parallel loop
  const RegistrationResult r = register_rigid(xs, pose.apply(ys), ro);
  return std::get<RigidStage>(r.transform.stages().front()).similarity.compose(pose);
}

// The hypotheses sorted best first, one per group moving `probe` less than distinct_mm apart.
std::vector<PoseHypothesis> distinct(std::vector<PoseHypothesis> h, const Points& probe,
                                     double distinct_mm, std::size_t keep) {
  std::stable_sort(h.begin(), h.end(), [](const PoseHypothesis& a, const PoseHypothesis& b) {
    return a.score < b.score;
  });
  std::vector<PoseHypothesis> out;
  for (const PoseHypothesis& c : h) {
    if (out.size() >= keep) break;
    const Points moved = c.pose.apply(probe);
    const bool twin = std::any_of(out.begin(), out.end(), [&](const PoseHypothesis& k) {
      return std::sqrt((k.pose.apply(probe) - moved).rowwise().squaredNorm().mean()) < distinct_mm;
    });
    if (!twin) out.push_back(c);
  }
  return out;
}

// Each start refined (in parallel over starts on tbb) and scored.
std::vector<PoseHypothesis> refine_all(const std::vector<Similarity>& starts, const Points& xs,
                                       const Points& ys, const Points& yn, int iterations,
                                       const detail::SurfaceScore& scorer,
                                       const GlobalStartOptions& o) {
  std::vector<PoseHypothesis> out(starts.size());
  detail::for_each_range(o.backend, static_cast<Eigen::Index>(starts.size()), 1,
                         [&](Eigen::Index b, Eigen::Index e) {
                           for (Eigen::Index i = b; i < e; ++i) {
                             const auto k = static_cast<std::size_t>(i);
                             out[k] = scorer.score(refine(xs, ys, yn, starts[k], iterations, o));
                           }
                         });
  return out;
}

}  // namespace

std::vector<PoseHypothesis> within_prior(std::vector<PoseHypothesis> h, const Vec3& centroid,
                                         const GlobalStartOptions& o) {
  std::erase_if(h, [&](const PoseHypothesis& p) {
    const double offset = (p.pose.apply(centroid) - centroid).norm();
    const double cos_turn = std::clamp((p.pose.R.trace() - 1.0) / 2.0, -1.0, 1.0);
    const double turn_deg = std::acos(cos_turn) * 180.0 / std::numbers::pi;
    return (o.max_offset_mm > 0.0 && offset > o.max_offset_mm) ||
           (o.max_turn_deg > 0.0 && turn_deg > o.max_turn_deg);
  });
  return h;
}

const char* to_string(GlobalStartMethod m) {
  return m == GlobalStartMethod::none         ? "none"
         : m == GlobalStartMethod::multistart ? "multistart"
                                              : "features";
}

GlobalStartMethod parse_global_start(const std::string& name) {
  for (const GlobalStartMethod m :
       {GlobalStartMethod::none, GlobalStartMethod::multistart, GlobalStartMethod::features})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("global start '" + name + "': use none, multistart or features");
}

RegistrationResult rigid_from_start(const Points& X, const Points& Y, RigidOptions ro,
                                    const GlobalStart& start, const GlobalStartOptions& so) {
  if (start.hypotheses.empty()) return register_rigid(X, Y, ro);
  const Similarity& pose = start.hypotheses.front().pose;
  if (so.start_sigma_mm > 0.0) ro.sigma2 = so.start_sigma_mm * so.start_sigma_mm;
  if (ro.moving_normals.rows() == Y.rows())
    ro.moving_normals = pose.apply_to_normals(ro.moving_normals);
  RegistrationResult r = register_rigid(X, pose.apply(Y), ro);
  std::vector<Stage> stages{RigidStage{pose}};
  stages.insert(stages.end(), r.transform.stages().begin(), r.transform.stages().end());
  r.transform = Transform(std::move(stages));
  return r;
}

Similarity refine_pose(const PointSet& X, const PointSet& Y, const Similarity& pose,
                       const GlobalStartOptions& o) {
  check(X, Y, o);
  return refine(detail::even_rows(X.points, o.refine_points),
                detail::even_rows(Y.points, o.refine_points),
                detail::even_rows(normals_of(Y), o.refine_points), pose, o.refine_iterations, o);
}

PoseHypothesis score_pose(const PointSet& X, const PointSet& Y, const Similarity& pose,
                          const GlobalStartOptions& o) {
  check(X, Y, o);
  return detail::SurfaceScore(Y.points, normals_of(Y), detail::even_rows(X.points, o.score_points),
                              o.inlier_mm)
      .score(pose);
}

GlobalStart global_start(const PointSet& X, const PointSet& Y, const GlobalStartOptions& o) {
  GlobalStart gs;
  // Off, nothing of it applies: register_rigid's own checks (4 points) stand, not these (10).
  if (o.method == GlobalStartMethod::none) return gs;
  const long long t0 = detail::now_ns();
  check(X, Y, o);
  const Points yn = normals_of(Y);
  const detail::SurfaceScore scorer(Y.points, yn, detail::even_rows(X.points, o.score_points),
                                    o.inlier_mm);
  const std::vector<Similarity> starts =
      o.method == GlobalStartMethod::multistart
          ? grid_poses(X.points, Y.points, o)
          : detail::feature_poses(X.points, normals_of(X), Y.points, yn, o);
  gs.screened = static_cast<int>(starts.size());
  const Points probe = detail::even_rows(Y.points, 200);
  const Vec3 centroid = geometry::centroid(Y.points);
  // One pass: each start refined on `points` of each set, those within the prior, distinct, best
  // first, at most `keep`.
  auto pass = [&](const std::vector<Similarity>& from, Eigen::Index points, int iterations,
                  int keep) {
    return distinct(within_prior(refine_all(from, detail::even_rows(X.points, points),
                                            detail::even_rows(Y.points, points),
                                            detail::even_rows(yn, points), iterations, scorer, o),
                                 centroid, o),
                    probe, o.distinct_mm, static_cast<std::size_t>(keep));
  };
  // Screening: a short CPD from each start on few points.
  const std::vector<PoseHypothesis> screened =
      pass(starts, o.screen_points, o.screen_iterations, o.refined);
  // The best refined on more points, from where their screening ended.
  std::vector<Similarity> best;
  for (const PoseHypothesis& h : screened) best.push_back(h.pose);
  gs.hypotheses = pass(best, o.refine_points, o.refine_iterations, o.keep);
  gs.seconds = detail::seconds_since(t0);
  return gs;
}

}  // namespace vfreg::registration
