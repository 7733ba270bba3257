#include "vfreg/registration/estep.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>
#include <random>

#include "reference_cpd.hpp"
#include "test_sets.hpp"

namespace vfreg::registration {
namespace {

using testsets::random_cloud;

double max_rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

struct Case {
  Eigen::Index M, N;
  double w, sigma2;
  Backend backend;
};

class ExactEStep : public ::testing::TestWithParam<Case> {};

TEST_P(ExactEStep, MatchesTheStoredPosteriorMatrix) {
  const Case c = GetParam();
  const Points X = random_cloud(c.N, 1), Y = random_cloud(c.M, 2);
  const auto ref = reference::posterior(X, Y, c.sigma2, c.w);
  EStepResult e;
  estep_exact(X, Y, c.sigma2, c.w, c.backend, e);
  const Eigen::VectorXd P1 = ref.P.rowwise().sum(), Pt1 = ref.P.colwise().sum().transpose();
  EXPECT_LT(max_rel(e.P1, P1), 1e-12);
  EXPECT_LT(max_rel(e.Pt1, Pt1), 1e-12);
  EXPECT_LT(max_rel(e.PX, ref.P * X), 1e-12);
  EXPECT_NEAR(e.Np, ref.P.sum(), 1e-12 * ref.P.sum());
  EXPECT_NEAR(e.log_denominators, ref.log_denominators,
              1e-12 * std::abs(ref.log_denominators) + 1e-12);
  EXPECT_EQ(e.pairs, c.M * c.N);
}

INSTANTIATE_TEST_SUITE_P(Sizes, ExactEStep,
                         ::testing::Values(Case{1, 1, 0.0, 50.0, Backend::serial},
                                           Case{37, 53, 0.1, 30.0, Backend::serial},
                                           Case{37, 53, 0.1, 30.0, Backend::tbb},
                                           Case{101, 7, 0.5, 4.0, Backend::tbb},
                                           Case{9, 300, 0.0, 100.0, Backend::tbb},
                                           Case{300, 280, 0.2, 1.0, Backend::tbb}));

TEST(ExactEStep, MixingWeightsScaleEachCentroid) {
  const Points X = random_cloud(90, 21), Y = random_cloud(70, 22);
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(70, 0.001, 2.0);
  a *= 70.0 / a.sum();
  const auto ref = reference::posterior(X, Y, 8.0, 0.1, &a);
  for (double eps : {0.0, 1e-12}) {
    EStepResult e;
    if (eps > 0)
      estep_truncated(X, Y, 8.0, 0.1, eps, Backend::tbb, e, &a);
    else
      estep_exact(X, Y, 8.0, 0.1, Backend::tbb, e, &a);
    EXPECT_LT(max_rel(e.P1, ref.P.rowwise().sum()), 1e-9);
    EXPECT_LT(max_rel(e.PX, ref.P * X), 1e-9);
  }
}

TEST(ExactEStep, SerialTbbAndThreadCountsAgree) {
  const Points X = random_cloud(1500, 3), Y = random_cloud(1300, 4);
  EStepResult serial, parallel, one;
  estep_exact(X, Y, 20.0, 0.1, Backend::serial, serial);
  estep_exact(X, Y, 20.0, 0.1, Backend::tbb, parallel);
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    estep_exact(X, Y, 20.0, 0.1, Backend::tbb, one);
  }
  EXPECT_LT(max_rel(parallel.P1, serial.P1), 1e-13);
  EXPECT_LT(max_rel(parallel.PX, serial.PX), 1e-13);
  EXPECT_LT(max_rel(one.P1, parallel.P1), 1e-13);
  EXPECT_EQ(parallel.Pt1, serial.Pt1);  // each x's row sum does not depend on the split
}

TEST(TruncatedEStep, StaysWithinItsStatedBound) {
  const Points X = random_cloud(800, 5), Y = random_cloud(700, 6);
  for (double eps : {1e-6, 1e-9, 1e-12}) {
    const double sigma2 = 0.25, w = 0.1;
    EStepResult exact, trunc;
    estep_exact(X, Y, sigma2, w, Backend::tbb, exact);
    estep_truncated(X, Y, sigma2, w, eps, Backend::tbb, trunc);
    const double bound =
        double(X.rows()) * double(Y.rows()) * eps / outlier_constant(sigma2, w, Y.rows(), X.rows());
    EXPECT_LT(trunc.pairs, exact.pairs / 4) << "eps " << eps;
    EXPECT_LE((trunc.P1 - exact.P1).cwiseAbs().maxCoeff(),
              bound * exact.P1.cwiseAbs().maxCoeff() + bound);
    EXPECT_LE((trunc.Pt1 - exact.Pt1).cwiseAbs().maxCoeff(), bound);
    EXPECT_LE(max_rel(trunc.PX, exact.PX), bound);
    EXPECT_LT(max_rel(trunc.P1, exact.P1), 1e3 * eps);  // and far better than the bound in practice
  }
}

TEST(FastExp, WithinOneE13OfStdExp) {
  const int n = 1'000'003;
  std::vector<double> x(n), y(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-708.0, 0.0);
  for (int i = 0; i < n; ++i) x[i] = i < 1000 ? -i * 1e-3 : u(rng);
  exp_nonpositive(x.data(), y.data(), n);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(y[i] - std::exp(x[i])) / std::exp(x[i]));
  EXPECT_LT(worst, 1e-13) << "kernel " << estep_kernel_name();
  double tail[4] = {-708.5, -800.0, -1e300, -std::numeric_limits<double>::infinity()}, out[4];
  exp_nonpositive(tail, out, 4);
  for (double v : out) EXPECT_EQ(v, 0.0);
  double zero = 0.0, one = 0.0;
  exp_nonpositive(&zero, &one, 1);
  EXPECT_EQ(one, 1.0);
}

TEST(Correspondences, AreTheLargestPosteriors) {
  const Points X = random_cloud(120, 8), Y = random_cloud(90, 9);
  const auto ref = reference::posterior(X, Y, 5.0, 0.1);
  for (double eps : {0.0, 1e-12}) {
    const Correspondences c = correspondences(X, Y, 5.0, 0.1, Backend::tbb, eps);
    for (Eigen::Index m = 0; m < Y.rows(); ++m) {
      Eigen::Index n;
      const double best = ref.P.row(m).maxCoeff(&n);
      EXPECT_EQ(c.index[m], n);
      EXPECT_NEAR(c.posterior[m], best, 1e-12);
    }
    for (Eigen::Index n = 0; n < X.rows(); ++n) {
      Eigen::Index m;
      ref.P.col(n).maxCoeff(&m);
      EXPECT_EQ(c.reverse[n], m);
    }
  }
}

}  // namespace
}  // namespace vfreg::registration
