#include "vfreg/geometry/bernstein.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::geometry {
namespace {

Points hodograph(const Points& c) {
  const Eigen::Index n = c.rows() - 1;
  if (n < 1) return Points::Zero(1, 3);
  Points h(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    h.row(i) = static_cast<double>(n) * (c.row(i + 1) - c.row(i));
  return h;
}

Vec3 de_casteljau(const Points& c, double t) {
  std::array<Vec3, BernsteinCurve::kMaxDegree + 1> b;
  const Eigen::Index n = c.rows();
  for (Eigen::Index i = 0; i < n; ++i) b[i] = c.row(i).transpose();
  for (Eigen::Index r = n - 1; r > 0; --r) {
    for (Eigen::Index i = 0; i < r; ++i) b[i] = (1.0 - t) * b[i] + t * b[i + 1];
  }
  return b[0];
}

// Bernstein basis B_{i,n}(t) for every sample: N × (n + 1).
Eigen::MatrixXd basis(const Eigen::VectorXd& t, int n) {
  Eigen::MatrixXd B(t.size(), n + 1);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    // Build row by the recurrence B_{i,r} = (1−t)B_{i,r−1} + t·B_{i−1,r−1}.
    B.row(k).setZero();
    B(k, 0) = 1.0;
    for (int r = 1; r <= n; ++r) {
      for (int i = r; i > 0; --i) B(k, i) = (1.0 - t[k]) * B(k, i) + t[k] * B(k, i - 1);
      B(k, 0) *= 1.0 - t[k];
    }
  }
  return B;
}

// Gauss–Legendre rule of kOrder points on [-1, 1], roots of P_n found by Newton (Golub-free and
// exact to rounding, so no table of constants to mistype).
constexpr int kOrder = 16;
struct GaussLegendre {
  std::array<double, kOrder> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kOrder; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (kOrder + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= kOrder; ++k) {
          const double pk = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1, p1 = pk;
        }
        dp = kOrder * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre& gauss_legendre() {
  static const GaussLegendre rule;
  return rule;
}
constexpr int kArcPieces = 32;  // composite rule pieces over the whole of [0, 1]

}  // namespace

BernsteinCurve::BernsteinCurve(Points control) : control_(std::move(control)) {
  if (control_.rows() < 2 || control_.rows() > kMaxDegree + 1) {
    throw std::invalid_argument("BernsteinCurve: degree must be in 1.." +
                                std::to_string(kMaxDegree) + ", got " +
                                std::to_string(control_.rows() - 1));
  }
  require_finite(control_, "BernsteinCurve control points");
  hodograph1_ = hodograph(control_);
  hodograph2_ = hodograph(hodograph1_);
}

Vec3 BernsteinCurve::evaluate(double t) const {
  return de_casteljau(control_, t);
}

Vec3 BernsteinCurve::derivative(double t, int order) const {
  switch (order) {
    case 0:
      return evaluate(t);
    case 1:
      return de_casteljau(hodograph1_, t);
    case 2:
      return de_casteljau(hodograph2_, t);
    default:
      return Vec3::Zero();
  }
}

Points BernsteinCurve::evaluate(const Eigen::VectorXd& t) const {
  Points out(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) out.row(i) = evaluate(t[i]).transpose();
  return out;
}

double BernsteinCurve::arc_length(double t0, double t1) const {
  const GaussLegendre& gl = gauss_legendre();
  double total = 0.0;
  const int pieces = std::max(1, static_cast<int>(std::ceil(kArcPieces * std::abs(t1 - t0))));
  const double h = (t1 - t0) / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double mid = t0 + (p + 0.5) * h, half = 0.5 * h;
    for (int k = 0; k < kOrder; ++k)
      total += gl.w[k] * half * derivative(mid + half * gl.x[k]).norm();
  }
  return total;
}

double BernsteinCurve::foot_point(const Vec3& p, double t) const {
  t = std::clamp(t, 0.0, 1.0);
  for (int it = 0; it < 30; ++it) {
    const Vec3 r = evaluate(t) - p, d1 = derivative(t, 1), d2 = derivative(t, 2);
    const double g = r.dot(d1), H = d1.squaredNorm() + r.dot(d2);
    // Newton on the squared distance; fall back to a gradient step where it is not convex.
    const double step = H > 0.0 ? g / H : g / std::max(d1.squaredNorm(), 1e-300);
    const double next = std::clamp(t - step, 0.0, 1.0);
    if (std::abs(next - t) < 1e-15) return next;
    t = next;
  }
  return t;
}

Points resample_arc_length(const BernsteinCurve& curve, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw std::invalid_argument("resample_arc_length: spacing must be > 0");
  }
  // Table of cumulative arc length at pieces, then Newton on s(t) = target inside each piece.
  constexpr int kTable = 256;
  Eigen::VectorXd ts(kTable + 1), s(kTable + 1);
  s[0] = 0.0, ts[0] = 0.0;
  for (int i = 1; i <= kTable; ++i) {
    ts[i] = static_cast<double>(i) / kTable;
    s[i] = s[i - 1] + curve.arc_length(ts[i - 1], ts[i]);
  }
  const double total = s[kTable];
  if (!(total > 0.0)) throw std::invalid_argument("resample_arc_length: the curve has zero length");
  const double segments = std::max(1.0, std::round(total / spacing));
  if (segments > 1e7) throw std::invalid_argument("resample_arc_length: spacing too small");
  const auto n = static_cast<Eigen::Index>(segments);
  Points out(n + 1, 3);
  for (Eigen::Index k = 0; k <= n; ++k) {
    const double target = total * static_cast<double>(k) / segments;
    const auto hi = std::upper_bound(s.data(), s.data() + kTable + 1, target) - s.data();
    const int i = std::clamp<int>(static_cast<int>(hi) - 1, 0, kTable - 1);
    double t = ts[i] + (ts[i + 1] - ts[i]) * (target - s[i]) / std::max(s[i + 1] - s[i], 1e-300);
    for (int it = 0; it < 20; ++it) {
      const double speed = curve.derivative(t).norm();
      if (!(speed > 0.0)) break;
      const double err = s[i] + curve.arc_length(ts[i], t) - target;
      const double next = std::clamp(t - err / speed, ts[i], ts[i + 1]);
      if (std::abs(next - t) < 1e-15) break;
      t = next;
    }
    out.row(k) = curve.evaluate(t).transpose();
  }
  return out;
}

namespace {

// Joint Levenberg–Marquardt over the control points C and the interior parameters t of
// min Σ |c(t_i) − p_i|², with the (diagonal) t block eliminated by its Schur complement. Unlike
// alternating foot-point steps, which converge linearly, this converges quadratically at a
// zero-residual fit. On noisy data the joint optimum can fold the curve into a small loop that
// threads the noise, or bunch the parameters until the curve nearly stops and kinks; a step that
// makes the curve longer than `limits.length`, slower anywhere than `limits.speed` or more curved
// anywhere than `limits.curvature` is refused.
// Returns the rounds taken.
struct Shape {
  double length = 0.0;     // arc length
  double speed = 0.0;      // least |c'(t)| over a dense grid
  double curvature = 0.0;  // largest |c' × c''| / |c'|³ over the grid
};
Shape shape_of(const BernsteinCurve& c) {
  Shape s{c.arc_length(), std::numeric_limits<double>::infinity(), 0.0};
  for (int k = 0; k <= 256; ++k) {
    const Vec3 d1 = c.derivative(k / 256.0, 1), d2 = c.derivative(k / 256.0, 2);
    const double speed = d1.norm();
    s.speed = std::min(s.speed, speed);
    if (speed > 0.0)
      s.curvature = std::max(s.curvature, d1.cross(d2).norm() / (speed * speed * speed));
  }
  return s;
}

int refine_jointly(const Points& samples, const BernsteinFitOptions& o, const Shape& limits,
                   Points& C, Eigen::VectorXd& t) {
  const int degree = o.degree;
  const Eigen::Index N = samples.rows(), K = 3 * (degree + 1);
  auto residuals = [&](const Points& ctrl, const Eigen::VectorXd& params) {
    return Points(Eigen::MatrixXd(basis(params, degree)) * Eigen::MatrixXd(ctrl) -
                  Eigen::MatrixXd(samples));
  };
  double cost = residuals(C, t).squaredNorm();
  double mu = -1.0;
  int round = 0;
  for (; round < o.max_iterations && cost > 0.0; ++round) {
    const Eigen::MatrixXd B = basis(t, degree);
    const BernsteinCurve curve(C);
    const Points R = residuals(C, t);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(K, K);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(K);
    std::vector<Eigen::VectorXd> coupling(static_cast<size_t>(N));
    Eigen::VectorXd gt = Eigen::VectorXd::Zero(N), htt = Eigen::VectorXd::Zero(N);
    for (Eigen::Index i = 0; i < N; ++i) {
      for (int j = 0; j <= degree; ++j) {
        for (int d = 0; d < 3; ++d) g[3 * j + d] += B(i, j) * R(i, d);
        for (int k = 0; k <= degree; ++k) {
          for (int d = 0; d < 3; ++d) H(3 * j + d, 3 * k + d) += B(i, j) * B(i, k);
        }
      }
      if (i == 0 || i == N - 1) continue;  // ends stay at 0 and 1
      const Vec3 D = curve.derivative(t[i]);
      Eigen::VectorXd c(K);
      for (int j = 0; j <= degree; ++j) c.segment<3>(3 * j) = B(i, j) * D;
      coupling[i] = std::move(c);
      gt[i] = D.dot(R.row(i).transpose());
      htt[i] = D.squaredNorm();
    }
    if (mu < 0.0) mu = 1e-6 * H.diagonal().mean();
    bool improved = false;
    for (int attempt = 0; attempt < 30 && !improved; ++attempt) {
      Eigen::MatrixXd S = H;
      S.diagonal().array() += mu;
      Eigen::VectorXd rhs = -g;
      for (Eigen::Index i = 1; i + 1 < N; ++i) {
        const double inv = 1.0 / (htt[i] + mu);
        S.noalias() -= inv * coupling[i] * coupling[i].transpose();
        rhs += inv * gt[i] * coupling[i];
      }
      const Eigen::VectorXd dC = S.ldlt().solve(rhs);
      Points C_next = C;
      for (int j = 0; j <= degree; ++j) C_next.row(j) += dC.segment<3>(3 * j).transpose();
      Eigen::VectorXd t_next = t;
      for (Eigen::Index i = 1; i + 1 < N; ++i) {
        t_next[i] = std::clamp(t[i] - (gt[i] + coupling[i].dot(dC)) / (htt[i] + mu), 0.0, 1.0);
      }
      const Shape next_shape = shape_of(BernsteinCurve(C_next));
      const bool folds = next_shape.length > limits.length || next_shape.speed < limits.speed ||
                         next_shape.curvature > limits.curvature;
      const double next_cost = folds ? cost : residuals(C_next, t_next).squaredNorm();
      if (std::isfinite(next_cost) && next_cost < cost) {
        const double change = cost - next_cost;
        C = std::move(C_next), t = std::move(t_next);
        cost = next_cost, mu = std::max(mu / 3.0, 1e-300);
        improved = true;
        if (change <= o.tolerance * cost) return round + 1;
      } else {
        mu *= 4.0;
      }
    }
    if (!improved) break;
  }
  return round;
}

}  // namespace

BernsteinFit fit_bernstein(const Points& samples, const BernsteinFitOptions& o) {
  if (o.degree < 1 || o.degree > BernsteinCurve::kMaxDegree) {
    throw std::invalid_argument("fit_bernstein: degree must be in 1.." +
                                std::to_string(BernsteinCurve::kMaxDegree));
  }
  if (samples.rows() < o.degree + 1) {
    throw std::invalid_argument("fit_bernstein: degree " + std::to_string(o.degree) +
                                " needs at least " + std::to_string(o.degree + 1) +
                                " samples, got " + std::to_string(samples.rows()));
  }
  require_finite(samples, "fit_bernstein samples");
  const Eigen::VectorXd chord = cumulative_arc_length(samples);
  const double total = chord[chord.size() - 1];
  if (!(total > 0.0)) throw std::invalid_argument("fit_bernstein: the samples all coincide");

  // Chord-length parameters and their least-squares control points, then the joint refinement.
  Eigen::VectorXd t = chord / total;
  const Eigen::MatrixXd B = basis(t, o.degree);
  Points C = B.colPivHouseholderQr().solve(Eigen::MatrixXd(samples));
  const Shape start = shape_of(BernsteinCurve(C));
  const Shape limits{(1.0 + o.max_length_gain) * start.length, o.min_speed_ratio * start.speed,
                     o.max_curvature_ratio * start.curvature};
  const int rounds = refine_jointly(samples, o, limits, C, t);
  BernsteinFit fit{BernsteinCurve(C), t, 0.0, rounds};
  // Report the true distances: each sample to its foot point on the final curve.
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    fit.parameters[i] = fit.curve.foot_point(samples.row(i).transpose(), fit.parameters[i]);
  }
  fit.rms =
      std::sqrt((fit.curve.evaluate(fit.parameters) - samples).rowwise().squaredNorm().mean());
  return fit;
}

}  // namespace vfreg::geometry
