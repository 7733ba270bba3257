// DReg on the phantom: better than textbook nonrigid CPD, a VF curve error below the rigid
// stage's, and the usual contract.

#include "vfreg/registration/deformable.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flank.hpp"
#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/family.hpp"
#include "vfreg/phantom/phantom.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

struct Fixture {
  phantom::Phantom ph = phantom::make_phantom();
  geometry::PointSet Pa = geometry::sample_surface(ph.model, {.spacing = 1.5, .seed = 3});
  Points truth = ph.deform(Pa.points);
  geometry::KdTree explored{Points(ph.exploration.points.topRows(ph.exploration_inliers))};

  double region_rms(const Transform& T) const {
    const Points moved = T.apply(Pa.points);
    double s = 0;
    int n = 0;
    for (Eigen::Index m = 0; m < truth.rows(); ++m) {
      if (explored.nearest(truth.row(m).transpose()).distance2 >= 4.0) continue;
      s += (moved.row(m) - truth.row(m)).squaredNorm(), ++n;
    }
    return std::sqrt(s / n);
  }
  double curve_error(const Transform& T) const {  // ε_o, eq. 5, on the explored part of the curve
    const Points c = T.apply(ph.curve_model);
    double e = 0;
    int n = 0;
    for (Eigen::Index i = 0; i < c.rows(); i += 10) {
      if (explored.nearest(ph.curve_deformed.row(i).transpose()).distance2 > 4.0) continue;
      e += std::pow(
          geometry::closest_point_on_polyline(ph.curve_deformed, c.row(i).transpose()).distance, 2),
          ++n;
    }
    return std::sqrt(e / n);
  }
};

TEST(Deformable, DoesNotSlideOnThePhantom) {
  const Fixture f;
  const auto dreg = register_deformable(f.ph.exploration, f.Pa, {});
  const auto textbook = register_nonrigid(f.ph.exploration.points, f.Pa.points, {});
  const auto rigid = register_rigid(f.ph.exploration.points, f.Pa.points, {});
  EXPECT_EQ(dreg.transform.kind(), "rigid+nonrigid+rigid");
  EXPECT_LT(f.region_rms(dreg.transform), 1.0);  // measured 0.55 mm (perf/RESULTS.md)
  EXPECT_LT(f.region_rms(dreg.transform), f.region_rms(rigid.transform));
  EXPECT_LT(f.region_rms(dreg.transform), 0.4 * f.region_rms(textbook.transform));
  EXPECT_LT(f.curve_error(dreg.transform), f.curve_error(rigid.transform));
  EXPECT_LT((dreg.transform.apply(f.Pa.points) - dreg.moved).cwiseAbs().maxCoeff(), 1e-9);
}

// The second, weighted rigid pass started from the first pass's pose: two rigid stages chained,
// the transform still reproducing `moved`, and the result near the landed one on the phantom.
TEST(Deformable, WeightedRigidPassFromTheFirstPoseChainsItsStages) {
  const Fixture f;
  DeformableOptions o;
  o.weighted_rigid_from_first = true;
  const auto chained = register_deformable(f.ph.exploration, f.Pa, o);
  const auto landed = register_deformable(f.ph.exploration, f.Pa, {});
  EXPECT_EQ(chained.transform.kind(), "rigid+rigid+nonrigid+rigid");
  EXPECT_LT((chained.transform.apply(f.Pa.points) - chained.moved).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(f.region_rms(chained.transform), f.region_rms(landed.transform) + 0.2);
}

// A bare point-set model (a .txt without normals): DReg estimates the normals its point-to-plane
// pulls need, and comes out near the run with the mesh's normals — not at isotropic CPD's error.
TEST(Deformable, EstimatesTheNormalsABareModelLacks) {
  const Fixture f;
  const geometry::PointSet bare{f.Pa.points, {}};
  const auto with = register_deformable(f.ph.exploration, f.Pa, {});
  const auto without = register_deformable(f.ph.exploration, bare, {});
  DeformableOptions iso;
  iso.tangential_weight = 1.0;
  const auto isotropic = register_deformable(f.ph.exploration, bare, iso);
  const double w = f.region_rms(with.transform), b = f.region_rms(without.transform),
               i = f.region_rms(isotropic.transform);
  EXPECT_LT(b, 1.15 * w + 0.05) << "with the mesh's normals " << w;
  EXPECT_LT(b, i) << "isotropic " << i;
}

TEST(Deformable, ProgressNumbersBothStagesAndCancels) {
  const Fixture f;
  int last = 0;
  DeformableOptions o;
  o.progress = [&](const IterationInfo& i) {
    EXPECT_GT(i.iteration,
              last);  // on across stages (a refused SQUAREM step is counted, not shown)
    last = i.iteration;
    return i.iteration < 40;
  };
  const auto r = register_deformable(f.ph.exploration, f.Pa, o);
  EXPECT_EQ(r.stats.termination, Termination::cancelled);
  EXPECT_GE(last, 40);
  EXPECT_LE(last, 41);
  EXPECT_EQ(r.stats.iterations, last);
}

// Scan lines 5 mm apart over a surface with a 3 mm bump pushed up: a narrow isotropic field drags
// the model sideways onto the lines; point-to-plane pulls (tangential weight 0) bend it and leave
// it in place.
TEST(Deformable, PointToPlanePullsDoNotDragTheSurfaceOntoScanLines) {
  geometry::PointSet Y;
  const int n = 41;
  Y.points.resize(n * n, 3);
  Y.normals.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -20.0 + i, y = -20.0 + j;
      Y.points.row(i * n + j) << x, y, 0.02 * x * y;  // a gentle saddle: no sliding symmetry
      Y.normals.row(i * n + j) = Eigen::RowVector3d(-0.02 * y, -0.02 * x, 1.0).normalized();
    }
  geometry::PointSet X;
  std::vector<Eigen::RowVector3d> rows;
  for (double x = -20.0; x <= 20.0; x += 5.0)
    for (double y = -20.0; y <= 20.0; y += 0.5)
      rows.emplace_back(x, y, 0.02 * x * y + 3.0 * std::exp(-(x * x + y * y) / 128.0));
  X.points.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    X.points.row(static_cast<Eigen::Index>(i)) = rows[i];
  auto sideways = [&](double tangential_weight) {
    DeformableOptions o;
    o.beta_mm = 6.0;
    o.regularization_sigma_mm = 0.3;
    o.lambda = 1.0;
    o.tangential_weight = tangential_weight;
    o.coverage_sigmas = 0.0;
    const auto r = register_deformable(X, Y, o);
    // The sideways motion a rigid shift does not explain: x displacement minus its mean.
    const Eigen::VectorXd dx = r.moved.col(0) - Y.points.col(0);
    return std::sqrt((dx.array() - dx.mean()).square().mean());
  };
  const double isotropic = sideways(1.0), planes = sideways(0.0);
  std::printf("sideways x motion (RMS about its mean): isotropic %.3f mm, point-to-plane %.3f mm\n",
              isotropic, planes);
  EXPECT_GT(isotropic, 0.3);           // pulled toward the nearest line
  EXPECT_LT(planes, 0.4 * isotropic);  // stays put in the plane
  // Normals of any length work as their direction; zero normals fall back to isotropic pulls.
  {
    geometry::PointSet scaled = Y, none = Y;
    scaled.normals *= 3.0;
    none.normals.setZero();
    DeformableOptions o;
    o.beta_mm = 6.0;
    o.backend = Backend::serial;  // one summation order: the runs differ by rounding alone
    const auto a = register_deformable(X, Y, o), b = register_deformable(X, scaled, o);
    EXPECT_LT((a.moved - b.moved).cwiseAbs().maxCoeff(), 1e-6);  // mm
    o.tangential_weight = 1.0;
    const auto iso = register_deformable(X, Y, o);
    o.tangential_weight = 0.0;
    const auto zero = register_deformable(X, none, o);
    EXPECT_LT((zero.moved - iso.moved).cwiseAbs().maxCoeff(), 1e-9);
  }
  NonrigidOptions bad;
  bad.tangential_weight = 1.5;
  EXPECT_THROW(register_nonrigid(X.points, Y.points, bad), RegistrationError);
  bad.tangential_weight = 0.0;
  bad.moving_normals = Y.normals.topRows(5);
  EXPECT_THROW(register_nonrigid(X.points, Y.points, bad), RegistrationError);
}

// Family members of the tuning half (geometry/phantom/family.hpp) whose tissue bends: seed 22
// (a 2.7 mm bend and a twist, raster lines 2 mm apart with a hole the curve crosses, a bare scan)
// and seed 6 (a 2.2 mm bend, a twist and two pushes; lines 4.5 mm apart, an unexplored strip the
// curve runs into; a bare model). A rigid fit takes part of the bend as a tilt and a slide along
// the surface, and the nonrigid stage keeps them; the bending stage takes the bend with the pose
// and ends with no rigid part of its own. Known answer: the member's deformed curve.
TEST(Deformable, BendingStageTakesTheBendWithThePoseNotATiltAndASlide) {
  const std::vector<phantom::MemberSpec> specs = phantom::family_specs(24);
  for (const std::uint64_t seed : {22u, 6u}) {
    const phantom::Member m = phantom::make_member(specs[seed - 1]);
    ASSERT_EQ(m.spec.seed, seed);
    auto curve_rms = [&](const Transform& T) {  // ε_o (eq. 5) against the deformed curve
      const Points c = T.apply(m.curve_model);
      double e = 0;
      int n = 0;
      for (Eigen::Index i = 0; i < c.rows(); i += 10, ++n)
        e += std::pow(
            geometry::closest_point_on_polyline(m.curve_truth, c.row(i).transpose()).distance, 2);
      return std::sqrt(e / n);
    };
    std::vector<std::string> stages;
    DeformableOptions o;
    o.bend_beta_mm = 200.0;
    o.progress = [&](const IterationInfo& i) {
      if (stages.empty() || stages.back() != i.stage) stages.emplace_back(i.stage);
      return true;
    };
    const DeformableStart start = deformable_start(m.scan, m.model_points, o);
    EXPECT_TRUE(start.bent);
    const auto bent = register_deformable(m.scan, m.model_points, o, start);
    EXPECT_EQ((std::vector<std::string>{"rigid", "rigid, weighted", "bend", "nonrigid"}), stages);
    EXPECT_EQ(bent.transform.kind(), "rigid+nonrigid+rigid+nonrigid");
    EXPECT_LT((bent.transform.apply(m.model_points.points) - bent.moved).cwiseAbs().maxCoeff(),
              1e-9);
    const DeformableOptions off;  // the default: no bending stage
    const DeformableStart rigid = deformable_start(m.scan, m.model_points, off);
    EXPECT_FALSE(rigid.bent);
    // Bending a rigid start later is the same start (up to the parallel sums' order); a bent one
    // is left as it is.
    o.progress = nullptr;
    const DeformableStart later = bend_start(m.scan, m.model_points, o, rigid);
    EXPECT_TRUE(later.bent);
    EXPECT_LT((later.aligned.moved - start.aligned.moved).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(later.done.iterations, start.done.iterations);
    EXPECT_EQ(bend_start(m.scan, m.model_points, o, later).done.iterations, start.done.iterations);
    EXPECT_FALSE(bend_start(m.scan, m.model_points, off, rigid).bent);
    geometry::PointSet fewer;
    fewer.points = m.model_points.points.topRows(50);
    EXPECT_THROW(bend_start(m.scan, fewer, o, rigid), RegistrationError);
    const auto flat = register_deformable(m.scan, m.model_points, off);
    EXPECT_EQ(flat.transform.kind(), "rigid+nonrigid+rigid");
    const double with = curve_rms(bent.transform), without = curve_rms(flat.transform);
    std::printf("seed %d: curve RMS with the bending stage %.3f mm, without %.3f mm\n",
                static_cast<int>(seed), with, without);
    EXPECT_LT(with, without - 0.15) << seed;
  }
}

// A closed surface is no patch: its normals average to about 0, and DReg runs as without the
// bending stage, to the bit.
TEST(Deformable, NoBendingStageOnAClosedSurface) {
  const geometry::PointSet ball =
      geometry::sample_surface(geometry::make_icosphere(20.0, 3), {.count = 600, .seed = 5});
  geometry::PointSet X = ball;
  X.normals.resize(0, 3);
  for (Eigen::Index m = 0; m < X.size(); ++m) {
    X.points.row(m) *= 1.0 + 0.05 * X.points(m, 2) / 20.0;  // a mild squash
    X.points.row(m) += Eigen::RowVector3d(2.0, -1.0, 0.5);
  }
  DeformableOptions o, off;
  o.backend = off.backend = Backend::serial;
  o.bend_beta_mm = 200.0;
  EXPECT_FALSE(deformable_start(X, ball, o).bent);
  const auto a = register_deformable(X, ball, o), b = register_deformable(X, ball, off);
  EXPECT_EQ(a.transform.kind(), "rigid+nonrigid+rigid");
  EXPECT_EQ((a.moved - b.moved).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Deformable, RejectsBadOptions) {
  const Fixture f;
  DeformableOptions o;
  o.beta_mm = 0;
  EXPECT_THROW(register_deformable(f.ph.exploration, f.Pa, o), RegistrationError);
  EXPECT_THROW(register_deformable(geometry::PointSet{}, f.Pa, {}), RegistrationError);
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    DeformableOptions b;
    b.bend_beta_mm = bad;
    EXPECT_THROW(deformable_start(f.ph.exploration, f.Pa, b), RegistrationError) << bad;
    b.bend_beta_mm = 200.0;
    b.bend_lambda = bad;
    EXPECT_THROW(deformable_start(f.ph.exploration, f.Pa, b), RegistrationError) << bad;
    b.bend_lambda = 0.1;
    b.bend_min_flatness = bad;
    EXPECT_THROW(deformable_start(f.ph.exploration, f.Pa, b), RegistrationError) << bad;
  }

  DeformableOptions off;
  off.bend_lambda = 0.0;  // not used without a bending stage
  off.bend_beta_mm = 0.0;
  EXPECT_NO_THROW(deformable_start(f.ph.exploration, f.Pa, off));

  DeformableOptions warm;
  warm.warm_pose = geometry::Similarity{};
  warm.warm_sigma_mm = 0.0;
  EXPECT_THROW(deformable_start(f.ph.exploration, f.Pa, warm), RegistrationError);
  warm.warm_sigma_mm = 3.0;
  warm.warm_pose->t.x() = std::nan("");
  EXPECT_THROW(deformable_start(f.ph.exploration, f.Pa, warm), RegistrationError);
}

// A warm start (a previous batch's pose) puts the rigid stage in that pose's basin: on the blob's
// flank, where DReg's cold rigid start settles 1.4 mm off, a warm start near the truth (2 mm, 2°
// off) ends at it in fewer rigid iterations than the cold start takes; no global start runs.
TEST(Deformable, AWarmStartBeginsInThePreviousPosesBasin) {
  const Flank f;
  DeformableOptions cold;
  cold.bend_beta_mm = 0.0;
  const DeformableStart c = deformable_start(f.scan, f.model, cold);
  EXPECT_GT(f.covered_rms(c.aligned.moved), 1.0);
  DeformableOptions warm = cold;
  geometry::Similarity near = f.truth;
  near.R = geometry::rotation_about({1.0, 0.0, 0.0}, 2.0 * std::numbers::pi / 180.0) * near.R;
  near.t += geometry::Vec3(2.0, 0.0, 0.0);
  warm.warm_pose = near;
  warm.global_start.method = GlobalStartMethod::multistart;  // not run: the warm pose stands for it
  const DeformableStart w = deformable_start(f.scan, f.model, warm);
  EXPECT_LT(f.covered_rms(w.aligned.moved), 0.3);
  ASSERT_EQ(w.global.hypotheses.size(), 1u);
  EXPECT_LT((w.global.hypotheses[0].pose.t - near.t).norm(), 1e-12);
  EXPECT_LT(w.done.iterations, c.done.iterations);
  const RegistrationResult r = register_deformable(f.scan, f.model, warm, w);
  EXPECT_LT(f.covered_rms(r.moved), 0.3);
}

// An undeformed member of the second family (seed 7: smooth lobes, patches over half the organ,
// 14 % outliers, 0.44 mm noise): CPD's point-to-point rigid stage holds the scan's points to
// where the model's samples lie and ends about 1 mm along the surface from the true pose; the
// point-to-plane refinement of that start comes back by more than half of it. Known answer: the
// member's true map (a rigid motion).
TEST(Deformable, RefiningTheRigidStartToPlanesUndoesItsSlideOnUndeformedTissue) {
  const phantom::Member m =
      phantom::make_member(phantom::family_specs(24, 1, phantom::FamilyKind::lobes)[6]);
  ASSERT_EQ(m.spec.seed, 7u);
  ASSERT_FALSE(m.spec.deformed());
  const Points truth = m.deform(m.model_points.points);
  auto rms = [&](const Points& moved) {
    return std::sqrt((moved - truth).rowwise().squaredNorm().mean());
  };
  std::vector<std::string> stages;
  DeformableOptions o;
  const DeformableStart start = deformable_start(m.scan, m.model_points, o);
  o.progress = [&](const IterationInfo& i) {
    if (stages.empty() || stages.back() != i.stage) stages.emplace_back(i.stage);
    return true;
  };
  const RegistrationResult refined = refine_rigid_start(m.scan, m.model_points, o, start);
  EXPECT_EQ(stages, std::vector<std::string>{"rigid, to planes"});
  EXPECT_EQ(refined.transform.kind(), "rigid+rigid");  // the start's pass, then this one
  EXPECT_LT((refined.transform.apply(m.model_points.points) - refined.moved).cwiseAbs().maxCoeff(),
            1e-9);
  EXPECT_GT(refined.stats.iterations, start.aligned.stats.iterations);  // the start's pass counted
  const double before = rms(start.aligned.moved), after = rms(refined.moved);
  std::printf("model points against the truth: start %.3f mm, refined %.3f mm\n", before, after);
  EXPECT_LT(after, 0.6);  // measured 0.47 (start 1.14)
  EXPECT_LT(after, 0.6 * before);
  // A bent start is left as it is; a start of another moving set is refused.
  o.progress = nullptr;
  o.bend_beta_mm = 200.0;
  const DeformableStart bent = bend_start(m.scan, m.model_points, o, start);
  ASSERT_TRUE(bent.bent);
  EXPECT_EQ(refine_rigid_start(m.scan, m.model_points, o, bent).moved, bent.aligned.moved);
  geometry::PointSet fewer;
  fewer.points = m.model_points.points.topRows(50);
  EXPECT_THROW(refine_rigid_start(m.scan, fewer, {}, start), RegistrationError);
}

}  // namespace
}  // namespace vfreg::registration
