#include "em.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "vfreg/registration/errors.hpp"

namespace vfreg::registration::detail {
namespace {

constexpr Eigen::Index kMaxPoints = 50'000'000;

[[noreturn]] void bad(const std::string& what) { throw RegistrationError(RegistrationError::Kind::invalid_input, what); }

void check_set(const Points& P, const char* who, const char* name) {
  if (P.rows() == 0) bad(std::string(who) + ": the " + name + " set is empty");
  if (P.rows() > kMaxPoints) bad(std::string(who) + ": the " + name + " set has " + std::to_string(P.rows()) + " points (at most 50 million)");
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (!P.row(i).allFinite()) bad(std::string(who) + ": the " + name + " set has a NaN or infinite coordinate at row " + std::to_string(i));
  }
}

double diagonal(const Points& A, const Points& B) {
  const Eigen::RowVector3d lo = A.colwise().minCoeff().cwiseMin(B.colwise().minCoeff());
  const Eigen::RowVector3d hi = A.colwise().maxCoeff().cwiseMax(B.colwise().maxCoeff());
  return (hi - lo).norm();
}

bool use_truncation(const CommonOptions& o, double sigma2, double extent) {
  if (!(o.truncation > 0.0)) return false;
  return std::sqrt(2.0 * sigma2 * std::log(1.0 / o.truncation)) < o.truncate_below * extent;
}

}  // namespace

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double seconds_since(long long start_ns) { return static_cast<double>(now_ns() - start_ns) * 1e-9; }

void validate(const Points& X, const Points& Y, const CommonOptions& o, const char* who) {
  check_set(X, who, "fixed (X)");
  check_set(Y, who, "moving (Y)");
  const std::string w(who);
  if (!(o.w >= 0.0 && o.w < 1.0)) bad(w + ": w must be in [0, 1), got " + std::to_string(o.w));
  if (o.max_iterations < 1) bad(w + ": max_iterations must be >= 1");
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance)) bad(w + ": tolerance must be >= 0");
  if (!(o.sigma2 >= 0.0) || !std::isfinite(o.sigma2)) bad(w + ": sigma2 must be >= 0 (0: from the data)");
  if (!(o.min_sigma2 > 0.0)) bad(w + ": min_sigma2 must be > 0");
  if (!(o.truncation >= 0.0 && o.truncation < 1.0)) bad(w + ": truncation must be in [0, 1)");
}

Frame make_frame(const Points& X, const Points& Y, bool normalize) {
  Frame f;
  if (normalize) {
    Points both(X.rows() + Y.rows(), 3);
    both << X, Y;
    try {
      f.normalization = geometry::normalization_of(both);
    } catch (const std::invalid_argument&) {
      bad("registration: every point of both sets coincides");
    }
    f.X = f.normalization.apply(X);
    f.Y = f.normalization.apply(Y);
  } else {
    f.X = X;
    f.Y = Y;
  }
  return f;
}

double initial_sigma2(const Points& X, const Points& Y) {
  const double M = static_cast<double>(Y.rows()), N = static_cast<double>(X.rows());
  const double sx = X.rowwise().squaredNorm().sum(), sy = Y.rowwise().squaredNorm().sum();
  const Eigen::RowVector3d mx = X.colwise().sum(), my = Y.colwise().sum();
  return (M * sx + N * sy - 2.0 * mx.dot(my)) / (3.0 * M * N);
}

double run_em(const Frame& frame, double sigma2, const CommonOptions& o, const MStep& mstep, Points& TY,
              RegistrationStats& stats) {
  const double N = static_cast<double>(frame.X.rows());
  const double extent = diagonal(frame.X, frame.Y);
  const double scale2 = frame.normalization.scale * frame.normalization.scale;
  double previous = std::numeric_limits<double>::quiet_NaN(), regularizer = 0.0;
  EStepResult e;
  stats.termination = Termination::max_iterations;
  for (int it = 1; it <= o.max_iterations; ++it) {
    long long t0 = now_ns();
    if (use_truncation(o, sigma2, extent)) {
      estep_truncated(frame.X, TY, sigma2, o.w, o.truncation, o.backend, e);
      ++stats.truncated_iterations;
    } else {
      estep_exact(frame.X, TY, sigma2, o.w, o.backend, e);
    }
    stats.seconds_estep += seconds_since(t0);
    stats.pairs += e.pairs;
    if (!(e.Np > 1e-300) || !std::isfinite(e.Np)) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "registration: no point of X is explained by Y at iteration " + std::to_string(it) +
                                  " (σ² " + std::to_string(sigma2 * scale2) + "); the sets do not overlap or w is too large");
    }
    // Negative log-likelihood at this E-step (up to constants), plus the motion-field penalty.
    const double objective = -e.log_denominators + 1.5 * N * std::log(sigma2) + regularizer;
    t0 = now_ns();
    const double next = mstep(e, TY, regularizer);
    stats.seconds_mstep += seconds_since(t0);
    stats.iterations = it;
    stats.objective = objective;
    const double change = it == 1 ? std::numeric_limits<double>::infinity()
                                  : std::abs(objective - previous) / std::max(std::abs(objective), 1e-300);
    previous = objective;
    if (!std::isfinite(next)) {
      throw RegistrationError(RegistrationError::Kind::numerical, "registration: σ² became NaN at iteration " + std::to_string(it));
    }
    const bool floor = next <= o.min_sigma2;
    sigma2 = floor ? o.min_sigma2 : next;
    if (o.progress && !o.progress({it, sigma2 * scale2, objective, change})) {
      stats.termination = Termination::cancelled;
      break;
    }
    if (floor || change < o.tolerance) {
      stats.termination = Termination::converged;
      break;
    }
  }
  stats.sigma2 = sigma2 * scale2;
  return sigma2;
}

Correspondences final_correspondences(const Frame& frame, const Points& TY, double sigma2, const CommonOptions& o) {
  const double extent = diagonal(frame.X, frame.Y);
  return correspondences(frame.X, TY, sigma2, o.w, o.backend, use_truncation(o, sigma2, extent) ? o.truncation : 0.0);
}

}  // namespace vfreg::registration::detail
