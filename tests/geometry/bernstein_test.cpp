#include "vfreg/geometry/bernstein.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace vfreg::geometry {
namespace {

TEST(BernsteinCurve, EvaluatesEndpointsAndDerivatives) {
  const BernsteinCurve c(Points{{0, 0, 0}, {1, 2, 0}, {3, 2, 1}, {4, 0, 2}});
  EXPECT_TRUE(c.evaluate(0.0).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(c.evaluate(1.0).isApprox(Vec3(4, 0, 2)));
  EXPECT_TRUE(c.derivative(0.0).isApprox(3 * Vec3(1, 2, 0)));  // n·(P1 − P0)
  for (double t : {0.1, 0.37, 0.8}) {
    const double h = 1e-6;
    const Vec3 fd1 = (c.evaluate(t + h) - c.evaluate(t - h)) / (2 * h);
    const Vec3 fd2 = (c.derivative(t + h) - c.derivative(t - h)) / (2 * h);
    EXPECT_LT((c.derivative(t, 1) - fd1).norm(), 1e-7);
    EXPECT_LT((c.derivative(t, 2) - fd2).norm(), 1e-6);
  }
}

TEST(BernsteinCurve, ArcLengthOfALineAndAParabola) {
  // A straight line with uneven control points: length is the chord.
  EXPECT_NEAR(BernsteinCurve(Points{{0, 0, 0}, {0.1, 0, 0}, {3, 0, 0}}).arc_length(), 3.0, 1e-13);
  // Parabola y = x², x ∈ [0, 1] as a quadratic Bézier: length = √5/2 + asinh(2)/4.
  const BernsteinCurve p(Points{{0, 0, 0}, {0.5, 0, 0}, {1, 1, 0}});
  EXPECT_NEAR(p.arc_length(), std::sqrt(5.0) / 2 + std::asinh(2.0) / 4, 1e-12);
}

TEST(BernsteinFit, ReproducesAnExactPolynomialCurve) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10, 10);
  Points control(11, 3);
  for (int i = 0; i < 11; ++i) control.row(i) << 6.0 * i + u(rng) * 0.3, u(rng), 0.5 * u(rng);
  const BernsteinCurve truth(control);
  Eigen::VectorXd t(150);
  for (int i = 0; i < 150; ++i)
    t[i] = std::pow(static_cast<double>(i) / 149, 1.3);  // not chord-length
  const Points samples = truth.evaluate(t);
  const BernsteinFit fit = fit_bernstein(samples, {.degree = 10});
  EXPECT_LT(fit.rms, 1e-9);
  for (double s = 0; s <= 1.0; s += 0.01) {
    const Vec3 p = fit.curve.evaluate(s);
    const double foot = truth.foot_point(p, s);
    EXPECT_LT((truth.evaluate(foot) - p).norm(), 1e-9) << "t = " << s;
  }
}

TEST(BernsteinFit, NoisyCircleArcHasTheExpectedResidual) {
  const double r = 30.0, sigma = 0.1;
  const int n = 400;
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, sigma);
  Points samples(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 0.5 * std::numbers::pi * i / (n - 1);
    samples.row(i) << r * std::cos(a) + noise(rng), r * std::sin(a) + noise(rng), noise(rng);
  }
  const BernsteinFit fit = fit_bernstein(samples);
  // Isotropic noise: the distance to the curve has two of the three noise components.
  const double expected = sigma * std::sqrt(2.0);
  EXPECT_GT(fit.rms, 0.85 * expected);
  EXPECT_LT(fit.rms, 1.05 * expected);
  // No folds or hooks: the length and the shape stay those of the arc.
  EXPECT_NEAR(fit.curve.arc_length(), 0.5 * std::numbers::pi * r,
              0.005 * 0.5 * std::numbers::pi * r);
  double sum2 = 0.0, worst = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double e = std::abs(fit.curve.evaluate(k / 1000.0).head<2>().norm() - r);
    sum2 += e * e, worst = std::max(worst, e);
  }
  EXPECT_LT(std::sqrt(sum2 / 1001), 0.07);
  EXPECT_LT(worst, 2 * sigma);
}

TEST(BernsteinResample, SpacingIsUniformInArcLength) {
  const BernsteinCurve c(Points{{0, 0, 0}, {10, 20, 0}, {30, -10, 5}, {40, 10, 0}, {50, 0, 2}});
  const Points r = resample_arc_length(c, 0.5);
  const double total = c.arc_length();
  const auto n = r.rows() - 1;
  EXPECT_NEAR(total / n, 0.5, 0.5 / n);
  double t_prev = 0.0;
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double t = c.foot_point(r.row(k).transpose(), t_prev + 0.5 / total);
    EXPECT_NEAR(c.arc_length(t_prev, t), total / n, 1e-6 * total / n) << "sample " << k;
    t_prev = t;
  }
  EXPECT_LT((r.row(n).transpose() - c.evaluate(1.0)).norm(), 1e-9);
}

TEST(BernsteinFit, RejectsBadInput) {
  EXPECT_THROW(fit_bernstein(Points::Random(5, 3), {.degree = 10}), std::invalid_argument);
  EXPECT_THROW(fit_bernstein(Points::Ones(20, 3), {.degree = 3}), std::invalid_argument);
  EXPECT_THROW(fit_bernstein(Points::Random(50, 3), {.degree = 0}), std::invalid_argument);
  Points nan = Points::Random(20, 3);
  nan(3, 1) = std::nan("");
  EXPECT_THROW(fit_bernstein(nan, {.degree = 3}), std::invalid_argument);
  EXPECT_THROW(BernsteinCurve(Points(1, 3)), std::invalid_argument);
  EXPECT_THROW(resample_arc_length(BernsteinCurve(Points::Zero(3, 3)), 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
