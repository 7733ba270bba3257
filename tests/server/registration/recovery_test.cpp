// Known transforms recovered: rigid and affine exactly, nonrigid within 1 % of the extent.

#include <gtest/gtest.h>

#include "test_sets.hpp"
#include "vfreg/registration/cpd.hpp"

namespace vfreg::registration {
namespace {

using namespace testsets;

const RigidStage& rigid_of(const RegistrationResult& r) {
  return std::get<RigidStage>(r.transform.stages().at(0));
}

TEST(RigidRecovery, RotationTranslationScaleExactly) {
  const Points Y = random_cloud(400, 11);
  std::mt19937 rng(12);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 5; ++trial) {
    const geometry::Similarity truth{
        geometry::rotation_about({g(rng), g(rng), g(rng)}, 0.6 * (trial + 1) / 5.0),
        {g(rng) * 5, g(rng) * 5, g(rng) * 5},
        0.8 + 0.1 * trial};
    const Points X = truth.apply(Y);
    RigidOptions o;
    o.scale = true;
    o.w = 0.0;
    o.tolerance = 1e-12;
    o.max_iterations = 500;
    const auto r = register_rigid(X, Y, o);
    const auto& S = rigid_of(r).similarity;
    EXPECT_LT((S.R - truth.R).norm(), 1e-8) << "trial " << trial;
    EXPECT_LT((S.t - truth.t).norm(), 1e-8 * 10);
    EXPECT_NEAR(S.s, truth.s, 1e-8);
    EXPECT_LT(rms(r.moved, X), 1e-8);
    EXPECT_EQ(r.stats.termination, Termination::converged);
  }
}

TEST(RigidRecovery, WithNoiseAndOutliers) {
  const Points Y = random_cloud(500, 13);
  const geometry::Similarity truth{geometry::rotation_about({1, -1, 0.5}, 0.4), {3, 1, -2}, 1.0};
  const Points X = with_outliers(with_noise(truth.apply(Y), 0.2, 14), 50, 15);
  const auto r = register_rigid(X, Y, {});
  const auto& S = rigid_of(r).similarity;
  EXPECT_LT((S.R - truth.R).norm(), 5e-3);
  EXPECT_LT((S.t - truth.t).norm(), 0.05);
  EXPECT_LT(rms(r.moved, truth.apply(Y)), 0.05);
  EXPECT_LT(std::abs((S.R.transpose() * S.R - geometry::Mat3::Identity()).norm()), 1e-12);
  EXPECT_NEAR(S.R.determinant(), 1.0, 1e-12);
}

TEST(RigidRecovery, ReflectionIsNeverReturned) {
  // A mirrored copy: the det fix must keep R a rotation.
  const Points Y = random_cloud(300, 16);
  Points X = Y;
  X.col(0) *= -1.0;
  const auto r = register_rigid(X, Y, {});
  EXPECT_NEAR(rigid_of(r).similarity.R.determinant(), 1.0, 1e-12);
}

TEST(AffineRecovery, ExactAndWithNoise) {
  const Points Y = random_cloud(400, 17);
  geometry::Mat3 B;
  B << 1.1, 0.2, -0.1, 0.05, 0.9, 0.15, -0.1, 0.1, 1.2;
  const Vec3 t(2, -1, 3);
  Points X = (Y * B.transpose()).rowwise() + t.transpose();
  AffineOptions o;
  o.w = 0.0;
  o.tolerance = 1e-12;
  o.max_iterations = 500;
  auto r = register_affine(X, Y, o);
  const auto& A = std::get<AffineStage>(r.transform.stages().at(0));
  EXPECT_LT((A.B - B).norm(), 1e-8);
  EXPECT_LT((A.t - t).norm(), 1e-8 * 10);
  r = register_affine(with_outliers(with_noise(X, 0.2, 18), 40, 19), Y, {});
  EXPECT_LT(rms(r.moved, X), 0.06);
}

class NonrigidRecovery : public ::testing::TestWithParam<NonrigidSolver> {};

TEST_P(NonrigidRecovery, KnownSmoothDeformation) {
  // An 80 mm blob bent by a few mm (the CPD paper's set-up: the data are the moved points), with
  // 1 % noise and 10 % outliers. Resampled, partial data are the phantom tests' business.
  const Points Y = blob(700, 21);
  const Points truth = deform(Y);
  const double ext = extent(Y);
  const Points X = with_outliers(with_noise(truth, 0.01 * ext / std::sqrt(3.0), 23), 70, 24);
  NonrigidOptions o;
  o.solver = GetParam();
  o.beta = 1.0;
  o.lambda = 3.0;
  if (GetParam() == NonrigidSolver::sparse) {
    // A local Wendland support (≈ 25 mm here) keeps G sparse; its norm penalizes bending less
    // than the Gaussian's, so it needs a larger λ for the same smoothness.
    o.wendland_support = 1.0;
    o.lambda = 200.0;
  }
  const auto r = register_nonrigid(X, Y, o);
  EXPECT_LT(rms(r.moved, truth), 0.01 * ext)
      << "solver " << r.stats.solver << " rank " << r.stats.rank;
  EXPECT_LT(rms(r.moved, truth), 0.5 * rms(Y, truth));
  // The transform object reproduces the moved set.
  EXPECT_LT((r.transform.apply(Y) - r.moved).cwiseAbs().maxCoeff(), 1e-9 * ext);
}

INSTANTIATE_TEST_SUITE_P(Solvers, NonrigidRecovery,
                         ::testing::Values(NonrigidSolver::dense, NonrigidSolver::lowrank,
                                           NonrigidSolver::sparse),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace vfreg::registration
