// The global start: on a scan of one flank of a closed organ moved by a known rigid motion, plain
// rigid CPD settles far from the truth and the global start's rigid mode recovers it; its
// hypotheses come best first and distinct, the serial and TBB backends agree, the truth scores
// better than a slide along the surface, and bad input is refused with a message.

#include "vfreg/registration/global_start.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "flank.hpp"
#include "moved_normals.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/blob.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/deformable.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

GlobalStartOptions multistart() {
  GlobalStartOptions o;
  o.method = GlobalStartMethod::multistart;
  return o;
}

// The same hypotheses to the bit (score, R and t), as the serial and TBB backends give.
void expect_same(const GlobalStart& a, const GlobalStart& b) {
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    EXPECT_EQ(a.hypotheses[i].score, b.hypotheses[i].score);
    EXPECT_EQ(a.hypotheses[i].pose.R, b.hypotheses[i].pose.R);
    EXPECT_EQ(a.hypotheses[i].pose.t, b.hypotheses[i].pose.t);
  }
}

TEST(GlobalStart, RecoversAFlankScanThatPlainRigidCpdGetsWrong) {
  const Flank f;
  ModeOptions plain;
  plain.mode = Mode::rigid;
  plain.global_start.method = GlobalStartMethod::none;
  plain.rigid_ending = RigidEnding::point_to_plane;  // point to point it ends 1.7 mm off
  const RegistrationResult wrong = register_by_mode(f.scan, f.model, plain);
  EXPECT_GT(f.covered_rms(wrong.moved), 5.0);  // the partial scan's pull: a wrong basin

  ModeOptions started = plain;
  started.global_start = multistart();
  const RegistrationResult right = register_by_mode(f.scan, f.model, started);
  EXPECT_LT(f.covered_rms(right.moved), 0.3);
  // The transform is the hypothesis' pose, then the rigid stage: together the known motion.
  geometry::Similarity found;
  for (const Stage& s : right.transform.stages())
    found = std::get<RigidStage>(s).similarity.compose(found);
  EXPECT_LT((found.R - f.truth.R).norm(), 0.01);
  EXPECT_LT((found.t - f.truth.t).norm(), 0.5);
}

// DReg's weighted second rigid pass on from a start turned 30°: its point-to-plane M-steps take
// the normals where the first pass put the model, so it stays at the truth.
TEST(GlobalStart, DRegsSecondPassTakesTheNormalsOfTheTurnedModel) {
  const Flank f(30.0, {0.0, 1.0, std::numbers::phi});  // an axis of the rotation grid
  DeformableOptions o;
  o.global_start = multistart();
  o.weighted_rigid_from_first = true;
  o.bend_beta_mm = 0.0;
  const DeformableStart start = deformable_start(f.scan, f.model, o);
  ASSERT_FALSE(start.global.hypotheses.empty());
  EXPECT_LT(f.covered_rms(start.aligned.moved), 0.035);  // 0.041 mm with Y's own normals
  geometry::Similarity found;
  for (const Stage& s : start.aligned.transform.stages())
    found = std::get<RigidStage>(s).similarity.compose(found);
  EXPECT_LT((found.R - f.truth.R).norm(), 0.01);
}

// The normals the second pass takes: Y's own turned by the start's pose, then the first pass'.
TEST(GlobalStart, MovedNormalsTurnWithTheStartsPose) {
  const Flank f;
  geometry::Similarity pose, pass;
  pose.R = geometry::rotation_about({0.0, 1.0, std::numbers::phi}, 30.0 * std::numbers::pi / 180.0);
  pose.t = geometry::Vec3(4.0, -2.0, 1.0);
  pass.R = geometry::rotation_about({1.0, 0.0, 0.0}, 0.05);
  RegistrationResult aligned;
  aligned.transform = Transform(std::vector<Stage>{RigidStage{pose}, RigidStage{pass}});
  aligned.moved = aligned.transform.apply(f.model.points);
  const Points n = detail::moved_normals(f.model, aligned);
  const Points expected = f.model.normals * (pass.R * pose.R).transpose();
  EXPECT_LT((n - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((n - f.model.normals).rowwise().norm().mean(), 0.25);  // not Y's own
}

TEST(GlobalStart, HypothesesAreDistinctBestFirstAndBackendsAgree) {
  const Flank f;
  GlobalStartOptions o = multistart();
  const GlobalStart tbb = global_start(f.scan, f.model, o);
  ASSERT_GE(tbb.hypotheses.size(), 2u);
  EXPECT_LE(tbb.hypotheses.size(), static_cast<std::size_t>(o.keep));
  EXPECT_EQ(tbb.screened, 1 + (1 + 12 * o.rotation_rings) * (1 + o.anchors));
  for (std::size_t i = 1; i < tbb.hypotheses.size(); ++i)
    EXPECT_LE(tbb.hypotheses[i - 1].score, tbb.hypotheses[i].score);
  // The best is the truth's basin; the runner-up another (moves the model by more than
  // distinct_mm).
  EXPECT_LT(f.covered_rms(tbb.hypotheses[0].pose.apply(f.model.points)), 1.5);
  EXPECT_GT(f.covered_rms(tbb.hypotheses[1].pose.apply(f.model.points)), 1.0);
  o.backend = Backend::serial;
  const GlobalStart serial = global_start(f.scan, f.model, o);
  expect_same(serial, tbb);
  EXPECT_TRUE(global_start(f.scan, f.model, {}).hypotheses.empty());  // method none
}

// FPFH + RANSAC on the flank: finite, distinct hypotheses best first, the same for a seed and on
// either backend, the best within 1 mm of the truth (0.36 mm; the runner-up, another basin, 57).
TEST(GlobalStart, FeaturesFindTheFlankDeterministically) {
  const Flank f;
  GlobalStartOptions o;
  o.method = GlobalStartMethod::features;
  const GlobalStart a = global_start(f.scan, f.model, o);
  ASSERT_GE(a.hypotheses.size(), 2u);
  EXPECT_EQ(a.screened, o.feature_poses);
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    const PoseHypothesis& h = a.hypotheses[i];
    EXPECT_TRUE(h.pose.R.allFinite() && h.pose.t.allFinite() && std::isfinite(h.score));
    EXPECT_LT((h.pose.R * h.pose.R.transpose() - geometry::Mat3::Identity()).norm(), 1e-9);
    if (i > 0) {
      EXPECT_LE(a.hypotheses[i - 1].score, h.score);
    }
    for (std::size_t j = 0; j < i; ++j)  // distinct: they move the model apart
      EXPECT_GT(
          std::sqrt((h.pose.apply(f.model.points) - a.hypotheses[j].pose.apply(f.model.points))
                        .rowwise()
                        .squaredNorm()
                        .mean()),
          o.distinct_mm * 0.5);
  }
  EXPECT_LT(f.covered_rms(a.hypotheses[0].pose.apply(f.model.points)), 1.0);  // 0.36 mm
  o.backend = Backend::serial;
  const GlobalStart b = global_start(f.scan, f.model, o);
  expect_same(b, a);
  o.seed = 2;
  const GlobalStart c = global_start(f.scan, f.model, o);
  ASSERT_FALSE(c.hypotheses.empty());
  EXPECT_LT(f.covered_rms(c.hypotheses[0].pose.apply(f.model.points)),
            1.0);  // another seed: 0.36 mm
}

TEST(GlobalStart, TheTruthScoresBetterThanASlideAlongTheSurface) {
  const Flank f;
  const PoseHypothesis at_truth = score_pose(f.scan, f.model, f.truth);
  geometry::Similarity slid = f.truth;
  slid.t += f.truth.R * geometry::Vec3(6.0, 0.0, 0.0);  // along the flank
  const PoseHypothesis off = score_pose(f.scan, f.model, slid);
  EXPECT_LT(at_truth.score, 0.02);
  EXPECT_GT(at_truth.inlier_fraction, 0.99);
  EXPECT_LT(at_truth.residual_mm, 0.2);
  EXPECT_GT(off.score, 2.0 * at_truth.score);
}

// Off (the default), the global start checks nothing: the rigid mode and DReg take the few points
// register_rigid takes, as before it existed.
TEST(GlobalStart, OffItLeavesSmallSetsToTheRigidAndDeformableChecks) {
  Points Y(5, 3);
  Y << 0, 0, 0, 10, 0, 0, 0, 8, 0, 0, 0, 6, 4, 5, 3;
  geometry::Similarity truth;
  truth.R = geometry::rotation_about({0.0, 0.0, 1.0}, 0.1);
  truth.t = geometry::Vec3(0.5, -0.3, 0.2);
  PointSet X, model;
  X.points = truth.apply(Y);
  model.points = Y;
  ModeOptions rigid;
  rigid.mode = Mode::rigid;
  ASSERT_EQ(rigid.global_start.method, GlobalStartMethod::none);
  const RegistrationResult r = register_by_mode(X, model, rigid);
  EXPECT_LT((r.moved - X.points).norm(), 1e-3);
  EXPECT_EQ(r.moved, register_rigid(X.points, Y, RigidOptions{}).moved);  // as without a start

  const geometry::TriangleMesh mesh = phantom::blob_mesh(2);
  const PointSet small = geometry::sample_surface(mesh, {.count = 8, .seed = 3});
  PointSet moved = small;
  moved.points = truth.apply(small.points);
  const RegistrationResult d = register_deformable(moved, small, DeformableOptions{});
  EXPECT_EQ(d.moved.rows(), 8);
  EXPECT_TRUE(d.moved.allFinite());
}

// The rigid mode ends point to point unless asked, whether or not the model has normals.
TEST(GlobalStart, TheRigidModeEndsPointToPointUnlessAsked) {
  const Flank f;
  ASSERT_TRUE(f.model.has_normals());
  ModeOptions o;
  o.mode = Mode::rigid;
  o.max_iterations = 30;
  o.backend = Backend::serial;
  RigidOptions ro;
  ro.w = o.w, ro.max_iterations = o.max_iterations, ro.tolerance = o.tolerance,
  ro.backend = o.backend;
  auto apart = [&] {
    return (register_by_mode(f.scan, f.model, o).moved -
            register_rigid(f.scan.points, f.model.points, ro).moved)
        .norm();
  };
  EXPECT_LT(apart(), 1e-9);
  o.rigid_ending = RigidEnding::point_to_plane;
  ro.moving_normals = f.model.normals;
  EXPECT_LT(apart(), 1e-9);
}

TEST(GlobalStart, RefusesBadInputWithAMessage) {
  const Flank f;
  auto message = [&](const PointSet& X, const PointSet& Y, const GlobalStartOptions& o) {
    try {
      (void)global_start(X, Y, o);
    } catch (const RegistrationError& e) {
      EXPECT_EQ(e.kind(), RegistrationError::Kind::invalid_input);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}, f.model, multistart()).find("scan (X) set has 0 points (at least 10)"),
            std::string::npos);
  PointSet nan = f.scan;
  nan.points(7, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(nan, f.model, multistart()).find("NaN or infinite coordinate at row 7"),
            std::string::npos);
  PointSet few;
  few.points = f.model.points.topRows(4);
  EXPECT_NE(message(f.scan, few, multistart()).find("model (Y) set has 4 points"),
            std::string::npos);
  // Each field out of range, refused with its name, whichever method runs.
  const std::vector<std::pair<std::function<void(GlobalStartOptions&)>, std::string>> bad_fields{
      {[](auto& o) { o.max_rotation_deg = -1.0; }, "max_rotation_deg must be in [0, 180], got -1"},
      {[](auto& o) { o.max_rotation_deg = std::numeric_limits<double>::quiet_NaN(); },
       "max_rotation_deg"},
      {[](auto& o) { o.rotation_rings = -1; }, "rotation_rings must be >= 0, got -1"},
      {[](auto& o) { o.anchors = -2; }, "anchors must be >= 0, got -2"},
      {[](auto& o) { o.voxel_mm = 0.0; }, "voxel_mm must be finite and > 0"},
      {[](auto& o) { o.feature_radius_mm = std::numeric_limits<double>::infinity(); },
       "feature_radius_mm"},
      {[](auto& o) { o.ransac_iterations = 0; }, "ransac_iterations must be >= 1, got 0"},
      {[](auto& o) { o.ransac_inlier_mm = -4.0; }, "ransac_inlier_mm"},
      {[](auto& o) { o.feature_poses = 0; }, "feature_poses must be >= 1"},
      {[](auto& o) { o.screen_points = -1; }, "screen_points must be >= 0, got -1"},
      {[](auto& o) { o.screen_iterations = 0; }, "screen_iterations must be >= 1"},
      {[](auto& o) { o.refine_points = -5; }, "refine_points must be >= 0"},
      {[](auto& o) { o.refine_iterations = 0; }, "refine_iterations must be >= 1"},
      {[](auto& o) { o.refined = 0; }, "refined must be >= 1"},
      {[](auto& o) { o.coarse_sigma_mm = 0.0; }, "coarse_sigma_mm must be finite and > 0, got 0"},
      {[](auto& o) { o.inlier_mm = 0.0; }, "inlier_mm must be finite and > 0, got 0"},
      {[](auto& o) { o.score_points = -1; }, "score_points must be >= 0"},
      {[](auto& o) { o.distinct_mm = -1.0; }, "distinct_mm must be finite and > 0"},
      {[](auto& o) { o.keep = 0; }, "keep must be >= 1, got 0"},
      {[](auto& o) { o.start_sigma_mm = -1.0; }, "start_sigma_mm must be finite and >= 0"},
      {[](auto& o) { o.max_offset_mm = -1.0; }, "max_offset_mm must be finite and >= 0"},
      {[](auto& o) { o.max_turn_deg = 200.0; }, "max_turn_deg must be in [0, 180]"},
      {[](auto& o) { o.method = static_cast<GlobalStartMethod>(7); },
       "method must be none, multistart or features"},
      {[](auto& o) { o.backend = static_cast<Backend>(7); }, "backend must be serial or tbb"},
  };
  for (const auto& [spoil, expected] : bad_fields)
    for (const GlobalStartMethod method :
         {GlobalStartMethod::multistart, GlobalStartMethod::features}) {
      GlobalStartOptions o = multistart();
      o.method = method;
      spoil(o);
      EXPECT_NE(message(f.scan, f.model, o).find("global_start: " + expected), std::string::npos)
          << expected << " / " << to_string(method) << ": " << message(f.scan, f.model, o);
    }
  GlobalStartOptions all = multistart();  // 0 points: all of them
  all.screen_points = all.refine_points = all.score_points = 0;
  all.rotation_rings = all.anchors = 0;
  EXPECT_EQ(global_start(f.scan, f.model, all).screened,
            2);  // the model's own pose, and the grid's one
  EXPECT_THROW(parse_global_start("ransac"), std::invalid_argument);
  EXPECT_EQ(parse_global_start("features"), GlobalStartMethod::features);
}

// The pose prior: a bound on the centroid's offset drops every hypothesis beyond it; the truth's
// (13 mm, 12°) stays within 20 mm and 20°, and none is left within 1 mm and 1°.
TEST(GlobalStart, APosePriorDropsTheHypothesesBeyondIt) {
  const Flank f;
  GlobalStartOptions o = multistart();
  o.max_offset_mm = 20.0, o.max_turn_deg = 20.0;
  const GlobalStart bounded = global_start(f.scan, f.model, o);
  ASSERT_FALSE(bounded.hypotheses.empty());
  const geometry::Vec3 c = geometry::centroid(f.model.points);
  for (const PoseHypothesis& h : bounded.hypotheses) {
    EXPECT_LE((h.pose.apply(c) - c).norm(), 20.0);
    EXPECT_LE(std::acos(std::clamp((h.pose.R.trace() - 1.0) / 2.0, -1.0, 1.0)),
              20.0 * std::numbers::pi / 180.0);
  }
  EXPECT_LT(f.covered_rms(bounded.hypotheses[0].pose.apply(f.model.points)), 1.5);
  o.max_offset_mm = 1.0, o.max_turn_deg = 1.0;
  EXPECT_TRUE(global_start(f.scan, f.model, o).hypotheses.empty());
}

}  // namespace
}  // namespace vfreg::registration
