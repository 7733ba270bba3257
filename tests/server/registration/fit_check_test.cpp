// The fit check: a wrong basin (plain rigid CPD on a flank scan) is suspect because a distinct
// pose explains the scan better; the truth found by the global start is ok; a patch of a plane,
// which any slide along it fits, is suspect; an answer off the scan is suspect for its inliers;
// bad input is refused and a disabled check leaves the result unchecked.

#include "vfreg/registration/fit_check.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "flank.hpp"
#include "vfreg/geometry/normals.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

ModeOptions rigid_mode(GlobalStartMethod start) {
  ModeOptions o;
  o.mode = Mode::rigid;
  o.global_start.method = start;
  o.rigid_ending = RigidEnding::point_to_plane;  // from a wrong basin it slides farther off
  return o;
}

TEST(FitCheck, AWrongBasinIsSuspectAndTheGlobalStartsAnswerIsNot) {
  const Flank f;
  const RegistrationResult wrong =
      register_by_mode(f.scan, f.model, rigid_mode(GlobalStartMethod::none));
  ASSERT_GT(f.covered_rms(wrong.moved), 5.0);
  EXPECT_EQ(wrong.fit_check.verdict, api::FitVerdict::suspect);
  ASSERT_TRUE(wrong.fit_check.runner_up.exists());
  EXPECT_LT(wrong.fit_check.runner_up.score_gap, 0.0);  // another pose explains the scan better
  EXPECT_GT(wrong.fit_check.runner_up.curve_shift_mm, 5.0);
  EXPECT_NE(wrong.fit_check.reason.find("better"), std::string::npos) << wrong.fit_check.reason;

  const RegistrationResult right =
      register_by_mode(f.scan, f.model, rigid_mode(GlobalStartMethod::multistart));
  ASSERT_LT(f.covered_rms(right.moved), 0.3);
  EXPECT_EQ(right.fit_check.verdict, api::FitVerdict::ok) << right.fit_check.reason;
  EXPECT_TRUE(right.fit_check.reason.empty());
  EXPECT_GT(right.fit_check.inlier_fraction, 0.98);
  EXPECT_LT(right.fit_check.residual_mm, 0.2);  // 0.1 mm noise
  EXPECT_NEAR(right.fit_check.roughness_mm, 0.1, 0.05);
  ASSERT_TRUE(right.fit_check.runner_up.exists());
  EXPECT_GT(right.fit_check.runner_up.score_gap, 0.005);  // a look-alike 50 mm away: 0.010
}

// A 40 mm square of a flat 120 mm plane: every slide along the plane fits it as well.
TEST(FitCheck, APatchOfAPlaneIsAmbiguous) {
  geometry::HeightFieldOptions ho;
  ho.size_x = ho.size_y = 120.0;
  ho.cells_x = ho.cells_y = 40;
  const geometry::TriangleMesh plane =
      geometry::make_height_field([](double, double) { return 0.0; }, ho);
  const PointSet model = geometry::sample_surface(plane, {.count = 3000, .seed = 3});
  PointSet scan;
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < model.size(); ++i)
    if (std::abs(model.points(i, 0) - 10.0) < 20.0 && std::abs(model.points(i, 1) + 5.0) < 20.0)
      rows.push_back(i);
  scan.points.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    scan.points.row(static_cast<Eigen::Index>(i)) =
        model.points.row(rows[i]) + Eigen::RowVector3d(3.0, 2.0, 1.0);
  ModeOptions o = rigid_mode(GlobalStartMethod::none);
  o.rigid_ending = RigidEnding::point_to_point;
  const RegistrationResult r = register_by_mode(scan, model, o);
  EXPECT_EQ(r.fit_check.verdict, api::FitVerdict::suspect);
  ASSERT_TRUE(r.fit_check.runner_up.exists());
  EXPECT_LT(r.fit_check.runner_up.score_gap, 0.02);
  EXPECT_GT(r.fit_check.runner_up.curve_shift_mm, 2.0);
  EXPECT_GT(r.fit_check.inlier_fraction, 0.95);  // it fits; it is just not the only fit
}

// The check's inputs for the flank, the model placed by `pose` as the answer.
struct Placed {
  Points answer, normals, probe;
  FitCheckInput in;
  Placed(const Flank& f, const geometry::Similarity& pose, const GlobalStart* hypotheses) {
    answer = pose.apply(f.model.points);
    normals = f.model.normals * pose.R.transpose();
    probe = f.model.points.topRows(200);
    in = {&f.scan, &f.model, &answer, &normals, &probe, hypotheses};
  }
};

GlobalStart of(std::initializer_list<geometry::Similarity> poses) {
  GlobalStart g;
  for (const geometry::Similarity& p : poses) g.hypotheses.push_back(PoseHypothesis{p});
  return g;
}

TEST(FitCheck, AnAnswerOffTheScanExplainsItBadly) {
  const Flank f;
  const GlobalStart truth_only = of({f.truth});
  geometry::Similarity off = f.truth;
  off.t += geometry::Vec3(0.0, 0.0, 60.0);  // 60 mm above the flank, twice the blob's height
  const Placed p(f, off, &truth_only);
  FitCheckDetail d;
  const api::FitCheck c = check_fit(p.in, {}, &d);
  EXPECT_EQ(c.verdict, api::FitVerdict::suspect);
  EXPECT_LT(c.inlier_fraction, 0.1);
  EXPECT_NE(c.reason.find("of the scan lies within"), std::string::npos) << c.reason;
  ASSERT_TRUE(c.runner_up.exists());
  EXPECT_NEAR(c.runner_up.curve_shift_mm, 60.0, 1e-6);
  EXPECT_LT(c.runner_up.score_gap, -0.5);
  // The truth, or where the refinement of the answer's pose went (onto the flank): within 0.5 mm.
  EXPECT_LT(f.covered_rms(d.runner_up.pose.apply(f.model.points)), 0.5);
  EXPECT_LT((d.rigid_part.t - off.t).norm(), 1e-6);  // the answer's rigid part: `off` itself
  // The credible alternatives, as motions of the answer, put it on the flank.
  ASSERT_GE(d.alternatives.size(), 1u);
  for (const geometry::Similarity& a : d.alternatives)
    EXPECT_LT(f.covered_rms(a.apply(p.answer)), 0.5);

  const Placed at_truth(f, f.truth, &truth_only);  // the only hypothesis is the answer itself
  const api::FitCheck good = check_fit(at_truth.in);
  EXPECT_EQ(good.verdict, api::FitVerdict::ok) << good.reason;
  EXPECT_FALSE(good.runner_up.exists());  // none distinct from the answer
}

// The registration's own hypotheses pass through the check's pose prior like its own: a
// look-alike 100 mm away is no runner-up within 35 mm; without the prior it is.
TEST(FitCheck, TheRegistrationsOwnHypothesesMeetThePosePrior) {
  const Flank f;
  geometry::Similarity far = f.truth, near = f.truth;
  far.t += geometry::Vec3(100.0, 0.0, 0.0);
  near.t += geometry::Vec3(0.0, 0.0, 8.0);
  const GlobalStart hyps = of({f.truth, far, near});
  const Placed p(f, f.truth, &hyps);
  FitCheckOptions o;
  o.hypotheses.max_offset_mm = 35.0;
  FitCheckDetail d;
  const api::FitCheck bounded = check_fit(p.in, o, &d);
  ASSERT_TRUE(bounded.runner_up.exists());
  EXPECT_LT((d.runner_up.pose.t - near.t).norm(), 1e-12);  // `far` lies beyond 35 mm
  o.hypotheses.max_offset_mm = 0.0;
  EXPECT_EQ(check_fit(p.in, o).runner_up.exists(), true);
}

TEST(FitCheck, TooFewPointsAreSuspectAndBadInputIsRefused) {
  const Flank f;
  const GlobalStart none;
  const Placed p(f, f.truth, &none);
  const Points short_answer = p.answer.topRows(50);
  FitCheckInput bad = p.in;
  bad.answer = &short_answer;
  EXPECT_THROW(check_fit(bad), RegistrationError);
  const Points empty(0, 3);
  bad = p.in;
  bad.probe = &empty;
  EXPECT_THROW(check_fit(bad), RegistrationError);
  Points nan_probe = p.probe;
  nan_probe(3, 1) = std::nan("");
  bad = p.in;
  bad.probe = &nan_probe;
  EXPECT_THROW(check_fit(bad), RegistrationError);
  Points nan_answer = p.answer;
  nan_answer(7, 2) = HUGE_VAL;
  bad = p.in;
  bad.answer = &nan_answer;
  EXPECT_THROW(check_fit(bad), RegistrationError);
  bad.scan = nullptr;
  EXPECT_THROW(check_fit(bad), RegistrationError);
  const PointSet few{f.scan.points.topRows(5), {}};
  bad = p.in;
  bad.scan = &few;
  const api::FitCheck c = check_fit(bad);
  EXPECT_EQ(c.verdict, api::FitVerdict::suspect);
  EXPECT_NE(c.reason.find("too few points"), std::string::npos) << c.reason;
  FitCheckOptions off;
  off.enabled = false;
  EXPECT_EQ(check_fit(p.in, off).verdict, api::FitVerdict::unchecked);

  ModeOptions o = rigid_mode(GlobalStartMethod::none);
  o.fit_check.enabled = false;
  EXPECT_EQ(register_by_mode(f.scan, f.model, o).fit_check.verdict, api::FitVerdict::unchecked);
  // Register's smallest sets (4 points) come out suspect, never unchecked.
  const PointSet four{f.scan.points.topRows(4), {}};
  EXPECT_EQ(register_by_mode(four, f.model, rigid_mode(GlobalStartMethod::none)).fit_check.verdict,
            api::FitVerdict::suspect);
}

// The nonrigid and affine modes are checked as the rigid one is.
TEST(FitCheck, EveryModeIsChecked) {
  const Flank f;
  for (const Mode mode : {Mode::nonrigid, Mode::affine}) {
    ModeOptions o;
    o.mode = mode;
    const RegistrationResult r = register_by_mode(f.scan, f.model, o);
    EXPECT_NE(r.fit_check.verdict, api::FitVerdict::unchecked) << to_string(mode);
    EXPECT_TRUE(std::isfinite(r.fit_check.residual_mm) &&
                std::isfinite(r.fit_check.inlier_fraction));
    EXPECT_GT(r.fit_check.inlier_fraction, 0.5) << to_string(mode);
  }
}

TEST(FitCheck, LeadingRigidComposesTheRigidStagesBeforeAnyOther) {
  geometry::Similarity a, b;
  a.R = geometry::rotation_about({0, 0, 1}, 0.3), a.t = {1, 2, 3};
  b.R = geometry::rotation_about({1, 0, 0}, -0.2), b.t = {-4, 0, 5};
  NonrigidStage field;
  const Transform t(std::vector<Stage>{RigidStage{a}, RigidStage{b}, field, RigidStage{a}});
  const geometry::Similarity s = leading_rigid(t);
  const geometry::Vec3 x(7, -1, 2);
  EXPECT_LT((s.apply(x) - b.apply(a.apply(x))).norm(), 1e-12);
  EXPECT_LT((leading_rigid(Transform{}).apply(x) - x).norm(), 1e-15);
}

}  // namespace
}  // namespace vfreg::registration
