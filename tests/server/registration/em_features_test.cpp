// The EM machinery around the CPD steps: SQUAREM acceleration, the coarse-to-fine pyramid, σ²
// and regularization floors, a free rigid part, fixed and adaptive mixing weights.

#include <gtest/gtest.h>

#include "test_sets.hpp"
#include "vfreg/registration/cpd.hpp"

namespace vfreg::registration {
namespace {

using namespace testsets;

const geometry::Similarity& similarity_of(const RegistrationResult& r, size_t stage = 0) {
  return std::get<RigidStage>(r.transform.stages().at(stage)).similarity;
}

TEST(Squarem, ReachesThePlainFixedPointInFewerIterations) {
  const Points Y = blob(800, 41);
  const geometry::Similarity truth{geometry::rotation_about({1, 2, 0.5}, 0.3), {3, -2, 1}, 1.0};
  const Points X = with_noise(truth.apply(Y), 0.3, 42);
  RigidOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 2000;
  o.accelerate = false;
  const auto plain = register_rigid(X, Y, o);
  o.accelerate = true;
  const auto fast = register_rigid(X, Y, o);
  EXPECT_LT((similarity_of(plain).R - similarity_of(fast).R).norm(), 1e-5);
  EXPECT_LT((similarity_of(plain).t - similarity_of(fast).t).norm(), 1e-4);
  EXPECT_LT(fast.stats.iterations, plain.stats.iterations);
}

TEST(CoarseToFine, GivesTheSameRigidAnswerAsFullResolution) {
  const Points Y = blob(9000, 43);
  const geometry::Similarity truth{geometry::rotation_about({0, 1, 1}, 0.25), {4, 1, -3}, 1.0};
  const Points X = with_noise(truth.apply(Y), 0.3, 44);
  RigidOptions o;
  const auto pyramid = register_rigid(X, Y, o);
  o.coarse_points = 0;
  const auto full = register_rigid(X, Y, o);
  EXPECT_LT((similarity_of(pyramid).R - truth.R).norm(), 1e-3);
  EXPECT_LT((similarity_of(pyramid).R - similarity_of(full).R).norm(), 1e-4);
  EXPECT_LT(pyramid.stats.pairs, full.stats.pairs);  // the point of it
}

TEST(Floors, SigmaNeverFallsBelowItsFloor) {
  const Points Y = blob(400, 45);
  NonrigidOptions o;
  o.sigma2_floor = 1.5 * 1.5;
  const auto r = register_nonrigid(deform(Y), Y, o);
  EXPECT_GE(r.stats.sigma2, o.sigma2_floor * (1 - 1e-12));
  // A stiffer field under the regularization floor moves less than the textbook one.
  NonrigidOptions loose, stiff;
  stiff.regularization_sigma2 = 25.0;
  const Points X = with_noise(deform(Y), 0.3, 46);
  const double moved_loose = rms(register_nonrigid(X, Y, loose).moved, Y);
  const double moved_stiff = rms(register_nonrigid(X, Y, stiff).moved, Y);
  EXPECT_LT(moved_stiff, moved_loose);
}

TEST(RigidPart, IsRecoveredFreeOfThePenalty) {
  // A rotation plus a small bend: the free rigid part takes the rotation, the field the bend, where
  // the textbook field, penalized for all of it, falls short. (From much larger rotations the field
  // grabs the motion first: register_deformable runs a rigid stage before.)
  const Points Y = blob(600, 47);
  const geometry::Similarity motion{geometry::rotation_about({0.2, 0.1, 1}, 0.2), {10, 5, -4}, 1.0};
  const Points truth = motion.apply(deform(Y));
  NonrigidOptions o;
  o.rigid_part = RigidPart::rigid;
  const auto r = register_nonrigid(with_noise(truth, 0.2, 48), Y, o);
  const auto textbook = register_nonrigid(with_noise(truth, 0.2, 48), Y, {});
  EXPECT_LT(rms(r.moved, truth), 0.5 * rms(textbook.moved, truth));
  EXPECT_EQ(r.transform.kind(), "nonrigid+rigid");
  EXPECT_LT((r.transform.apply(Y) - r.moved).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(rms(r.moved, truth), 0.02 * extent(Y));
  // The rigid part holds most of the rotation (the split with a smooth field is not unique).
  const Eigen::AngleAxisd err(similarity_of(r, 1).R * motion.R.transpose());
  EXPECT_LT(std::abs(err.angle()), 0.1);
}

TEST(MixingWeights, UnexploredModelPointsStopPullingOnTheScan) {
  // Data cover half of the model: with the other half weighted out, rigid CPD is not dragged
  // towards the missing half.
  const Points Y = blob(1500, 49);
  const geometry::Similarity truth{geometry::rotation_about({1, 0, 1}, 0.2), {2, 3, 1}, 1.0};
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < Y.rows(); ++i)
    if (Y(i, 0) > 0) keep.push_back(i);
  Points X(keep.size(), 3);
  for (size_t i = 0; i < keep.size(); ++i)
    X.row(i) = truth.apply(Eigen::Vector3d(Y.row(keep[i]).transpose())).transpose();
  X = with_noise(X, 0.3, 50);
  RigidOptions o;
  o.centroid_weights = Eigen::VectorXd::Constant(Y.rows(), 1e-3);
  for (Eigen::Index i : keep) o.centroid_weights[i] = 1.0;
  const auto weighted = register_rigid(X, Y, o);
  EXPECT_LT(rms(weighted.moved, truth.apply(Y)), 0.3);
  // Weighting out the half the data do cover instead drags the model off.
  RigidOptions wrong;
  wrong.centroid_weights = Eigen::VectorXd::Ones(Y.rows()) - o.centroid_weights +
                           Eigen::VectorXd::Constant(Y.rows(), 1e-3);
  EXPECT_GT(rms(register_rigid(X, Y, wrong).moved, truth.apply(Y)), 1.0);
}

}  // namespace
}  // namespace vfreg::registration
