#include "em.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration::detail {
namespace {

constexpr Eigen::Index kMaxPoints = 50'000'000;

[[noreturn]] void bad(const std::string& what) {
  throw RegistrationError(RegistrationError::Kind::invalid_input, what);
}

void check_set(const Points& P, const char* who, const char* name) {
  if (P.rows() == 0) bad(std::string(who) + ": the " + name + " set is empty");
  if (P.rows() > kMaxPoints)
    bad(std::string(who) + ": the " + name + " set has " + std::to_string(P.rows()) +
        " points (at most 50 million)");
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (!P.row(i).allFinite())
      bad(std::string(who) + ": the " + name + " set has a NaN or infinite coordinate at row " +
          std::to_string(i));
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
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
double seconds_since(long long start_ns) {
  return static_cast<double>(now_ns() - start_ns) * 1e-9;
}

void check_moving_normals(const Points& normals, Eigen::Index points, const char* who) {
  if (normals.rows() != 0 && (normals.rows() != points || !normals.allFinite()))
    bad(std::string(who) + ": " + std::to_string(normals.rows()) + " moving normals for " +
        std::to_string(points) + " moving points (need one finite normal per point)");
}

double residual_sigma2(const Points& X, const EStepResult& e, const Points& T) {
  const double xPx = (X.rowwise().squaredNorm().transpose() * e.Pt1)(0);
  const double cross = (e.PX.array() * T.array()).sum();
  const double tPt = (T.rowwise().squaredNorm().transpose() * e.P1)(0);
  return (xPx - 2.0 * cross + tPt) / (e.Np * 3.0);
}

void validate(const Points& X, const Points& Y, const CommonOptions& o, const char* who) {
  check_set(X, who, "fixed (X)");
  check_set(Y, who, "moving (Y)");
  const std::string w(who);
  if (!(o.w >= 0.0 && o.w < 1.0)) bad(w + ": w must be in [0, 1), got " + std::to_string(o.w));
  if (o.max_iterations < 1) bad(w + ": max_iterations must be >= 1");
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance)) bad(w + ": tolerance must be >= 0");
  if (!(o.sigma2 >= 0.0) || !std::isfinite(o.sigma2))
    bad(w + ": sigma2 must be >= 0 (0: from the data)");
  if (!(o.min_sigma2 > 0.0)) bad(w + ": min_sigma2 must be > 0");
  if (!(o.truncation >= 0.0 && o.truncation < 1.0)) bad(w + ": truncation must be in [0, 1)");
  if (!(o.sigma2_floor >= 0.0) || !std::isfinite(o.sigma2_floor))
    bad(w + ": sigma2_floor must be >= 0");
  if (o.centroid_weights.size() != 0) {
    if (o.centroid_weights.size() != Y.rows()) {
      bad(w + ": " + std::to_string(o.centroid_weights.size()) + " centroid weights for " +
          std::to_string(Y.rows()) + " moving points");
    }
    if (!o.centroid_weights.allFinite() || (o.centroid_weights.array() < 0.0).any() ||
        !(o.centroid_weights.sum() > 0.0)) {
      bad(w + ": centroid weights must be finite, >= 0 and not all 0");
    }
  }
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

double starting_sigma2(const Frame& f, const CommonOptions& o) {
  return o.sigma2 > 0.0 ? o.sigma2 / (f.normalization.scale * f.normalization.scale)
                        : initial_sigma2(f.X, f.Y);
}

void run_em(const Frame& frame, const CommonOptions& o, const MStep& mstep, EmState& state,
            RegistrationStats& stats, double stop_sigma2) {
  const int base = stats.iterations;
  const double N = static_cast<double>(frame.X.rows());
  const double extent = diagonal(frame.X, frame.Y);
  const double scale2 = frame.normalization.scale * frame.normalization.scale;
  const double floor = o.sigma2_floor / scale2;
  double regularizer = 0.0;
  EStepResult e;
  const Eigen::Index M = state.TY.rows();
  if (state.weights.size() != M) {
    state.weights = o.centroid_weights.size() == M
                        ? Eigen::VectorXd(o.centroid_weights.cwiseMax(0.0))
                        : Eigen::VectorXd::Ones(M);
    if (!(state.weights.sum() > 0.0)) state.weights.setOnes();
    state.weights *= static_cast<double>(M) / state.weights.sum();
  }
  const Eigen::VectorXd* weights = o.centroid_weights.size() == M ? &state.weights : nullptr;

  // One EM map (TY, σ²) → (TY', σ²'): returns the objective at the input (negative log-likelihood
  // up to constants, plus the motion-field penalty of the output), or false where the input
  // explains no data point (possible for an extrapolated state).
  struct Step {
    double objective = 0.0, sigma2 = 0.0;
    bool ok = false;
  };
  auto em_map = [&](const Points& TY_in, double s2, Points& TY_out) {
    Step step;
    long long t0 = now_ns();
    if (use_truncation(o, s2, extent)) {
      estep_truncated(frame.X, TY_in, s2, o.w, o.truncation, o.backend, e, weights);
      stats.truncated_iterations += e.truncated ? 1 : 0;
    } else {
      estep_exact(frame.X, TY_in, s2, o.w, o.backend, e, weights);
    }
    stats.seconds_estep += seconds_since(t0);
    stats.pairs += e.pairs;
    if (!(e.Np > 1e-300) || !std::isfinite(e.Np)) return step;
    t0 = now_ns();
    const double next = mstep(frame.X, e, TY_out, regularizer);
    stats.seconds_mstep += seconds_since(t0);
    step.objective = -e.log_denominators + 1.5 * N * std::log(s2) + regularizer;
    step.sigma2 = std::isfinite(next) ? std::max({next, o.min_sigma2, floor}) : next;
    step.ok = std::isfinite(next) && std::isfinite(step.objective);
    return step;
  };
  auto fail = [&](int at, double s2) {
    throw RegistrationError(RegistrationError::Kind::numerical,
                            "registration: no point of X is explained by Y at iteration " +
                                std::to_string(at) + " (σ² " + std::to_string(s2 * scale2) +
                                "); the sets do not overlap or w is too large");
  };

  int it = 0;
  double previous = std::numeric_limits<double>::quiet_NaN();
  bool done = false;
  // Books an accepted step; decides whether EM goes on.
  auto account = [&](const Step& step) {
    stats.iterations = base + ++it;
    stats.objective = step.objective;
    const double change = std::isnan(previous) ? std::numeric_limits<double>::infinity()
                                               : std::abs(step.objective - previous) /
                                                     std::max(std::abs(step.objective), 1e-300);
    previous = step.objective;
    if (o.progress && !o.progress({base + it, step.sigma2 * scale2, step.objective, change})) {
      stats.termination = Termination::cancelled;
      return done = true;
    }
    if ((step.sigma2 <= o.min_sigma2 && floor < o.min_sigma2) || change < o.tolerance ||
        step.sigma2 <= stop_sigma2) {
      stats.termination = Termination::converged;
      return done = true;
    }
    if (it >= o.max_iterations) {
      stats.termination = Termination::max_iterations;
      return done = true;
    }
    return false;
  };

  Points T0 = std::move(state.TY), T1, T2, Tx, T3;
  double s0 = state.sigma2;
  while (!done) {
    // A plain step, and with acceleration a second one and a SQUAREM extrapolation through them
    // (Varadhan & Roland 2008), on the state (T(Y), log σ²) the E-step depends on.
    T1 = T0;
    const Step a = em_map(T0, s0, T1);
    if (!a.ok) fail(base + it + 1, s0);
    if (account(a) || !o.accelerate) {
      T0.swap(T1), s0 = a.sigma2;
      continue;
    }
    T2 = T1;
    const Step b = em_map(T1, a.sigma2, T2);
    if (!b.ok) fail(base + it + 1, a.sigma2);
    if (account(b)) {
      T0.swap(T2), s0 = b.sigma2;
      break;
    }
    const double l0 = std::log(s0), l1 = std::log(a.sigma2), l2 = std::log(b.sigma2);
    const double rr = (T1 - T0).squaredNorm() + (l1 - l0) * (l1 - l0);
    const double vv =
        (T2 - 2.0 * T1 + T0).squaredNorm() + (l2 - 2.0 * l1 + l0) * (l2 - 2.0 * l1 + l0);
    const double alpha = vv > 0.0 ? std::min(-1.0, -std::sqrt(rr / vv)) : -1.0;
    if (alpha == -1.0) {  // no curvature to exploit: s' would be the second step's result
      T0.swap(T2), s0 = b.sigma2;
      continue;
    }
    Tx = T0 - 2.0 * alpha * (T1 - T0) + alpha * alpha * (T2 - 2.0 * T1 + T0);
    const double sx = std::exp(l0 - 2.0 * alpha * (l1 - l0) + alpha * alpha * (l2 - 2.0 * l1 + l0));
    T3 = Tx;
    const Step c = em_map(Tx, std::max({sx, o.min_sigma2, floor}), T3);
    if (c.ok && c.objective <= b.objective) {
      if (account(c)) {
        T0.swap(T3), s0 = c.sigma2;
        break;
      }
      T0.swap(T3), s0 = c.sigma2;
    } else {
      stats.iterations = base + ++it;  // the extrapolation did not pay: go on from the second step
      T0.swap(T2), s0 = b.sigma2;
    }
  }
  state.TY = std::move(T0);
  state.sigma2 = s0;
  stats.sigma2 = s0 * scale2;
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
  for (Eigen::Index i = 0; i < P.rows(); i += step, ++count)
    sum += std::sqrt(tree.knn(P.row(i).transpose(), 2)[1].distance2);
  return sum / count;
}

void run_coarse_to_fine(const Frame& frame, const CommonOptions& o, const PhaseFactory& factory,
                        EmState& state, RegistrationStats& stats) {
  // Levels of 4× more points each, up to the full sets; a level hands over once σ is down to twice
  // its own sampling spacing, below which its subsample no longer describes the surface.
  std::vector<Eigen::Index> sizes;
  const Eigen::Index smaller = std::min(frame.X.rows(), frame.Y.rows());
  for (Eigen::Index n = o.coarse_points; o.coarse_points > 0 && 4 * n <= smaller; n *= 4)
    sizes.push_back(n);
  unsigned seed = 11;
  std::function<Points(const Points&)>
      carry;  // the previous level's T, valid until the next factory call
  for (const Eigen::Index n : sizes) {
    Frame sub{frame.normalization, subsample(frame.X, n, seed), subsample(frame.Y, n, seed + 1)};
    seed += 2;
    const double gap = 2.0 * spacing(sub.Y);
    EmState level{carry ? carry(sub.Y) : sub.Y, state.sigma2, {}};
    const Phase phase = factory(sub.Y, true);
    run_em(sub, o, phase.mstep, level, stats, gap * gap);
    state.sigma2 = level.sigma2;
    carry = phase.carry;
    if (stats.termination == Termination::cancelled) {
      state.TY = carry(frame.Y);
      return;
    }
  }
  if (carry) state.TY = carry(frame.Y);
  const Phase phase = factory(frame.Y, false);
  run_em(frame, o, phase.mstep, state, stats);
}

Correspondences final_correspondences(const Frame& frame, const EmState& state,
                                      const CommonOptions& o) {
  const double extent = diagonal(frame.X, frame.Y);
  return correspondences(frame.X, state.TY, state.sigma2, o.w, o.backend,
                         use_truncation(o, state.sigma2, extent) ? o.truncation : 0.0,
                         state.weights.size() == state.TY.rows() ? &state.weights : nullptr);
}

}  // namespace vfreg::registration::detail
