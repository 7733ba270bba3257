#include "em.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>
#include <string>

#include "vfreg/geometry/kdtree.hpp"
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
              RegistrationStats& stats, double stop_sigma2) {
  const int base = stats.iterations;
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
      stats.truncated_iterations += e.truncated ? 1 : 0;
    } else {
      estep_exact(frame.X, TY, sigma2, o.w, o.backend, e);
    }
    stats.seconds_estep += seconds_since(t0);
    stats.pairs += e.pairs;
    if (!(e.Np > 1e-300) || !std::isfinite(e.Np)) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "registration: no point of X is explained by Y at iteration " + std::to_string(base + it) +
                                  " (σ² " + std::to_string(sigma2 * scale2) + "); the sets do not overlap or w is too large");
    }
    // Negative log-likelihood at this E-step (up to constants), plus the motion-field penalty.
    const double objective = -e.log_denominators + 1.5 * N * std::log(sigma2) + regularizer;
    t0 = now_ns();
    const double next = mstep(frame.X, e, TY, regularizer);
    stats.seconds_mstep += seconds_since(t0);
    stats.iterations = base + it;
    stats.objective = objective;
    const double change = it == 1 ? std::numeric_limits<double>::infinity()
                                  : std::abs(objective - previous) / std::max(std::abs(objective), 1e-300);
    previous = objective;
    if (!std::isfinite(next)) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "registration: σ² became NaN at iteration " + std::to_string(base + it));
    }
    const bool floor = next <= o.min_sigma2;
    sigma2 = floor ? o.min_sigma2 : next;
    if (o.progress && !o.progress({base + it, sigma2 * scale2, objective, change})) {
      stats.termination = Termination::cancelled;
      break;
    }
    if (floor || change < o.tolerance || sigma2 <= stop_sigma2) {
      stats.termination = Termination::converged;
      break;
    }
  }
  stats.sigma2 = sigma2 * scale2;
  return sigma2;
}

namespace {

// A deterministic random subset of at most `count` rows.
Points subsample(const Points& P, Eigen::Index count, unsigned seed) {
  if (P.rows() <= count) return P;
  std::vector<Eigen::Index> idx(static_cast<size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) idx[i] = i;
  std::mt19937_64 rng(seed);
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto j = i + static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(P.rows() - i));
    std::swap(idx[i], idx[j]);
  }
  Points out(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) out.row(i) = P.row(idx[i]);
  return out;
}

}  // namespace

// Mean distance from each point to its nearest neighbour: the sampling spacing.
double spacing(const Points& P) {
  if (P.rows() < 2) return 0.0;
  const geometry::KdTree tree(P);
  const Eigen::Index step = std::max<Eigen::Index>(1, P.rows() / 500);
  double sum = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < P.rows(); i += step, ++count) sum += std::sqrt(tree.knn(P.row(i).transpose(), 2)[1].distance2);
  return sum / count;
}

double run_coarse_to_fine(const Frame& frame, double sigma2, const CommonOptions& o, const PhaseFactory& factory,
                          Points& TY, RegistrationStats& stats) {
  // Levels of 4× more points each, up to the full sets; a level hands over once σ is down to twice
  // its own sampling spacing, below which its subsample no longer describes the surface.
  std::vector<Eigen::Index> sizes;
  const Eigen::Index smaller = std::min(frame.X.rows(), frame.Y.rows());
  for (Eigen::Index n = o.coarse_points; o.coarse_points > 0 && 4 * n <= smaller; n *= 4) sizes.push_back(n);
  unsigned seed = 11;
  std::function<Points(const Points&)> carry;  // the previous level's T, valid until the next factory call
  for (const Eigen::Index n : sizes) {
    Frame sub{frame.normalization, subsample(frame.X, n, seed), subsample(frame.Y, n, seed + 1)};
    seed += 2;
    const double gap = 2.0 * spacing(sub.Y);
    Points TYs = carry ? carry(sub.Y) : sub.Y;
    const Phase phase = factory(sub.Y, true);
    sigma2 = run_em(sub, sigma2, o, phase.mstep, TYs, stats, gap * gap);
    carry = phase.carry;
    if (stats.termination == Termination::cancelled) {
      TY = carry(frame.Y);
      return sigma2;
    }
  }
  if (carry) TY = carry(frame.Y);
  const Phase phase = factory(frame.Y, false);
  return run_em(frame, sigma2, o, phase.mstep, TY, stats);
}

Correspondences final_correspondences(const Frame& frame, const Points& TY, double sigma2, const CommonOptions& o) {
  const double extent = diagonal(frame.X, frame.Y);
  return correspondences(frame.X, TY, sigma2, o.w, o.backend, use_truncation(o, sigma2, extent) ? o.truncation : 0.0);
}

}  // namespace vfreg::registration::detail
