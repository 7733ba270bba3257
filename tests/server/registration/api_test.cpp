// The engine's contract: progress and cancellation, typed errors on bad input, results that do
// not depend on the backend or thread count, transforms that apply to any points.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <limits>

#include "test_sets.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

using namespace testsets;

struct Pair {
  Points X, Y;
};
Pair pair(Eigen::Index n = 300) {
  const Points Y = blob(n, 31);
  return {with_noise(deform(Y), 0.2, 32), Y};
}

TEST(Progress, ReportsEveryIterationAndCancelsWithinOne) {
  const Pair p = pair();
  std::vector<IterationInfo> seen;
  NonrigidOptions o;
  o.progress = [&](const IterationInfo& info) {
    seen.push_back(info);
    return info.iteration < 3;
  };
  const auto r = register_nonrigid(p.X, p.Y, o);
  EXPECT_EQ(r.stats.termination, Termination::cancelled);
  EXPECT_EQ(r.stats.iterations, 3);
  ASSERT_EQ(seen.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(seen[i].iteration, i + 1);
  EXPECT_GT(seen[0].sigma2, seen[2].sigma2);  // σ² falls as the sets come together
  EXPECT_TRUE(std::isinf(seen[0].change));
  EXPECT_EQ(r.moved.rows(), p.Y.rows());  // a cancelled run still returns where it got to
}

TEST(Progress, StatsAddUp) {
  const Pair p = pair();
  const auto r = register_rigid(p.X, p.Y, {});
  EXPECT_EQ(r.stats.solver, "rigid");
  EXPECT_GT(r.stats.iterations, 1);
  EXPECT_GT(r.stats.seconds_estep, 0.0);
  EXPECT_LE(r.stats.seconds_setup + r.stats.seconds_estep + r.stats.seconds_mstep,
            r.stats.seconds_total);
  EXPECT_GE(r.stats.pairs, static_cast<long long>(p.X.rows()) * p.Y.rows());
  EXPECT_EQ(r.correspondences.index.size(), p.Y.rows());
}

TEST(Determinism, BackendsAndThreadCountsAgree) {
  const Pair p = pair(500);
  NonrigidOptions o;
  o.solver = NonrigidSolver::lowrank;
  o.backend = Backend::serial;
  const auto serial = register_nonrigid(p.X, p.Y, o);
  o.backend = Backend::tbb;
  const auto two = register_nonrigid(p.X, p.Y, o);
  RegistrationResult one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = register_nonrigid(p.X, p.Y, o);
  }
  EXPECT_EQ(serial.stats.iterations, two.stats.iterations);
  EXPECT_LT((serial.moved - two.moved).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((one.moved - two.moved).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Transform, AppliesToOtherPointsInTheCallersUnits) {
  const Pair p = pair();
  const auto r = register_nonrigid(p.X, p.Y, {});
  EXPECT_LT((r.transform.apply(p.Y) - r.moved).cwiseAbs().maxCoeff(), 1e-9);
  // A point of Y moves as Y's row does; a point between rows moves smoothly.
  const Vec3 y0 = p.Y.row(0).transpose();
  EXPECT_LT((r.transform.apply(y0) - r.moved.row(0).transpose()).norm(), 1e-9);
  Eigen::VectorXd d2 = (p.Y.rowwise() - p.Y.row(0)).rowwise().squaredNorm();
  d2[0] = 1e300;
  Eigen::Index near = 0;
  d2.minCoeff(&near);
  const Vec3 mid = 0.5 * (p.Y.row(0) + p.Y.row(near)).transpose();
  const Vec3 moved_mid = r.transform.apply(mid);
  EXPECT_LT((moved_mid - 0.5 * (r.moved.row(0) + r.moved.row(near)).transpose()).norm(), 0.1);
  EXPECT_EQ(r.transform.kind(), "nonrigid");
  const auto rigid = register_rigid(p.X, p.Y, {});
  EXPECT_LT((rigid.transform.apply(p.Y) - rigid.moved).cwiseAbs().maxCoeff(), 1e-12);
}

void expect_error(const std::function<void()>& call, const std::string& piece) {
  try {
    call();
    FAIL() << "no error; expected one mentioning '" << piece << "'";
  } catch (const RegistrationError& e) {
    EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
  }
}

TEST(Errors, BadInputIsRefusedWithAMessage) {
  const Pair p = pair(100);
  expect_error([&] { register_rigid(Points(0, 3), p.Y); }, "fixed (X) set is empty");
  expect_error([&] { register_nonrigid(p.X, Points(0, 3)); }, "moving (Y) set is empty");
  Points nan = p.X;
  nan(17, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { register_affine(nan, p.Y); }, "row 17");
  Points inf = p.Y;
  inf(3, 0) = std::numeric_limits<double>::infinity();
  expect_error([&] { register_nonrigid(p.X, inf); }, "row 3");
  RigidOptions w;
  w.w = 1.0;
  expect_error([&] { register_rigid(p.X, p.Y, w); }, "w must be in [0, 1)");
  NonrigidOptions beta;
  beta.beta = 0.0;
  expect_error([&] { register_nonrigid(p.X, p.Y, beta); }, "beta");
  NonrigidOptions lambda;
  lambda.lambda = -1.0;
  expect_error([&] { register_nonrigid(p.X, p.Y, lambda); }, "lambda");
  NonrigidOptions stiff;
  stiff.regularization_sigma2 = -1.0;
  expect_error([&] { register_nonrigid(p.X, p.Y, stiff); }, "regularization_sigma2");
  NonrigidOptions rank;
  rank.rank = 101;
  expect_error([&] { register_nonrigid(p.X, p.Y, rank); },
               "rank 101 is larger than the 100 points");
  expect_error([&] { register_rigid(Points::Ones(5, 3), Points::Ones(4, 3)); }, "coincides");
  expect_error([&] { register_affine(p.X, p.Y.topRows(3)); }, "at least 4 points");
  // A planar moving set leaves an affine map undetermined.
  Points flat = p.Y;
  flat.col(2).setZero();
  expect_error([&] { register_affine(p.X, flat); }, "planar");
  RigidOptions weights;
  weights.centroid_weights = Eigen::VectorXd::Ones(7);
  expect_error([&] { register_rigid(p.X, p.Y, weights); },
               "7 centroid weights for 100 moving points");
  weights.centroid_weights = Eigen::VectorXd::Zero(100);
  expect_error([&] { register_rigid(p.X, p.Y, weights); }, "not all 0");
  AffineOptions iters;
  iters.max_iterations = 0;
  expect_error([&] { register_affine(p.X, p.Y, iters); }, "max_iterations");
}

TEST(Errors, DisjointSetsFailCleanlyInsteadOfHanging) {
  const Pair p = pair(100);
  Points far = p.X;
  far.col(0).array() += 1e6;
  RigidOptions o;
  o.sigma2 = 1.0;  // a tiny σ² for sets a kilometre apart: nothing explains anything
  o.truncation = 0.0;
  try {
    register_rigid(far, p.Y, o);
    FAIL() << "expected a numerical error";
  } catch (const RegistrationError& e) {
    EXPECT_EQ(e.kind(), RegistrationError::Kind::numerical);
    EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfreg::registration
