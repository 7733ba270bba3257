#include "vfreg/registration/estep.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "estep_kernels.hpp"
#include "vfreg/geometry/kdtree.hpp"

namespace vfreg::registration {
namespace {

using detail::kMaxLanes;
using detail::kTileRows;
using Index = Eigen::Index;

constexpr double kFar = 1e100;  // padding centroids: their kernel value is exactly 0

// T(Y) by coordinate, padded to a multiple of the widest vector.
struct SoA {
  std::vector<double> x, y, z;
  Index M = 0, Mp = 0;
  explicit SoA(const Points& TY) : M(TY.rows()), Mp((TY.rows() + kMaxLanes - 1) / kMaxLanes * kMaxLanes) {
    x.assign(Mp, kFar), y.assign(Mp, kFar), z.assign(Mp, kFar);
    for (Index m = 0; m < M; ++m) x[m] = TY(m, 0), y[m] = TY(m, 1), z[m] = TY(m, 2);
  }
};

// Per-thread sums over the x tiles it processed.
struct Accum {
  std::vector<double> p1, pxx, pxy, pxz, buf, best_p;
  std::vector<std::int32_t> best_n;
  double log_sum = 0.0;
  Accum(Index Mp, bool tracking, bool tiles)
      : p1(Mp, 0.0), pxx(Mp, 0.0), pxy(Mp, 0.0), pxz(Mp, 0.0), buf(tiles ? kTileRows * Mp : 0) {
    if (tracking) best_p.assign(Mp, -1.0), best_n.assign(Mp, -1);
  }
};

template <class Body>
void for_each_chunk(Backend backend, Index count, Index grain, Body&& body) {
  if (backend == Backend::serial || count <= grain) {
    body(Index{0}, count);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Index>(0, count, grain),
                    [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); },
                    tbb::simple_partitioner());
}

// Sums the per-thread accumulators into `out` (P1, PX, Np, log_denominators); with tracking,
// keeps the largest posterior per centroid.
void combine(const std::vector<const Accum*>& parts, Index M, EStepResult& out, Correspondences* corr) {
  out.P1.setZero(M);
  out.PX.setZero(M, 3);
  out.log_denominators = 0.0;
  if (corr) corr->index.setConstant(M, -1), corr->posterior.setZero(M);
  for (const Accum* part : parts) {
    const Accum& a = *part;
    for (Index m = 0; m < M; ++m) {
      out.P1[m] += a.p1[m];
      out.PX(m, 0) += a.pxx[m], out.PX(m, 1) += a.pxy[m], out.PX(m, 2) += a.pxz[m];
      if (corr && a.best_p[m] > corr->posterior[m]) corr->posterior[m] = a.best_p[m], corr->index[m] = a.best_n[m];
    }
    out.log_denominators += a.log_sum;
  }
  out.Np = out.P1.sum();
}

void run_exact(const Points& X, const Points& TY, double sigma2, double w, Backend backend, EStepResult& out,
               Correspondences* corr) {
  const Index M = TY.rows(), N = X.rows();
  const SoA soa(TY);
  const detail::KernelSet& k = detail::kernels();
  const detail::TileInput in{soa.x.data(), soa.y.data(), soa.z.data(), soa.Mp, -0.5 / sigma2,
                             outlier_constant(sigma2, w, M, N)};
  out.Pt1.resize(N);
  if (corr) corr->reverse.resize(N);
  const bool tracking = corr != nullptr;
  tbb::enumerable_thread_specific<Accum> locals([&] { return Accum(soa.Mp, tracking, true); });
  const Index tiles = (N + kTileRows - 1) / kTileRows;
  const Index grain = std::max<Index>(1, (1 << 18) / (kTileRows * soa.Mp));
  for_each_chunk(backend, tiles, grain, [&](Index t0, Index t1) {
    Accum& a = locals.local();
    const detail::TileAccum acc{a.p1.data(), a.pxx.data(), a.pxy.data(), a.pxz.data(),
                                tracking ? a.best_p.data() : nullptr, tracking ? a.best_n.data() : nullptr, 0};
    for (Index t = t0; t < t1; ++t) {
      const Index n0 = t * kTileRows, count = std::min<Index>(kTileRows, N - n0);
      detail::TileAccum at = acc;
      at.n0 = n0;
      (tracking ? k.tile_tracking : k.tile)(in, X.data() + 3 * n0, count, a.buf.data(), at, out.Pt1.data() + n0,
                                            &a.log_sum, tracking ? corr->reverse.data() + n0 : nullptr);
    }
  });
  std::vector<const Accum*> parts;
  for (const Accum& a : locals) parts.push_back(&a);
  combine(parts, M, out, corr);
  out.pairs = static_cast<long long>(M) * N;
  out.sigma2 = sigma2;
}

void run_truncated(const Points& X, const Points& TY, double sigma2, double w, double epsilon, Backend backend,
                   EStepResult& out, Correspondences* corr) {
  const Index M = TY.rows(), N = X.rows();
  const double c = outlier_constant(sigma2, w, M, N);
  const double radius = std::sqrt(2.0 * sigma2 * std::log(1.0 / epsilon));
  const geometry::KdTree tree(TY);
  const bool tracking = corr != nullptr;
  out.Pt1.resize(N);
  if (corr) corr->reverse.setConstant(N, -1);
  struct Local {
    Accum sums;
    std::vector<Index> hits;
    std::vector<double> arg, kv;
    long long pairs = 0;
  };
  tbb::enumerable_thread_specific<Local> locals([&] { return Local{Accum(M, tracking, false), {}, {}, {}, 0}; });
  const double neg_half_inv_s2 = -0.5 / sigma2;
  const detail::ExpFn exp_fn = detail::kernels().exp;
  for_each_chunk(backend, N, 256, [&](Index n0, Index n1) {
    Local& l = locals.local();
    for (Index n = n0; n < n1; ++n) {
      const geometry::Vec3 x = X.row(n).transpose();
      l.hits.clear(), l.arg.clear();
      tree.for_each_within(x, radius, [&](Index m, double d2) {
        l.hits.push_back(m);
        l.arg.push_back(d2 * neg_half_inv_s2);
      });
      const auto k = static_cast<std::int64_t>(l.hits.size());
      l.kv.resize(l.hits.size());
      exp_fn(l.arg.data(), l.kv.data(), k);  // the same vectorized exp as the exact kernel
      double den = 0.0, best = -1.0;
      Index best_m = -1;
      for (std::int64_t i = 0; i < k; ++i) {
        den += l.kv[i];
        if (l.kv[i] > best) best = l.kv[i], best_m = l.hits[i];
      }
      l.pairs += k;
      const double d = den + c, inv = d > 0.0 ? 1.0 / d : 0.0;
      out.Pt1[n] = den * inv;
      l.sums.log_sum += std::log(d);
      if (tracking) corr->reverse[n] = static_cast<int>(best_m);
      for (std::int64_t i = 0; i < k; ++i) {
        const Index m = l.hits[i];
        const double p = l.kv[i] * inv;
        l.sums.p1[m] += p;
        l.sums.pxx[m] += p * x.x(), l.sums.pxy[m] += p * x.y(), l.sums.pxz[m] += p * x.z();
        if (tracking && p > l.sums.best_p[m]) l.sums.best_p[m] = p, l.sums.best_n[m] = static_cast<std::int32_t>(n);
      }
    }
  });
  std::vector<const Accum*> parts;
  long long pairs = 0;
  for (const Local& l : locals) parts.push_back(&l.sums), pairs += l.pairs;
  combine(parts, M, out, corr);
  out.pairs = pairs;
  out.sigma2 = sigma2;
}

}  // namespace

double outlier_constant(double sigma2, double w, Eigen::Index M, Eigen::Index N) {
  if (w <= 0.0) return 0.0;
  return std::pow(2.0 * std::numbers::pi * sigma2, 1.5) * (w / (1.0 - w)) * static_cast<double>(M) /
         static_cast<double>(N);
}

void estep_exact(const Points& X, const Points& TY, double sigma2, double w, Backend backend, EStepResult& out) {
  run_exact(X, TY, sigma2, w, backend, out, nullptr);
}

void estep_truncated(const Points& X, const Points& TY, double sigma2, double w, double epsilon, Backend backend,
                     EStepResult& out) {
  run_truncated(X, TY, sigma2, w, epsilon, backend, out, nullptr);
}

Correspondences correspondences(const Points& X, const Points& TY, double sigma2, double w, Backend backend,
                                double epsilon) {
  Correspondences corr;
  EStepResult scratch;
  if (epsilon > 0.0) run_truncated(X, TY, sigma2, w, epsilon, backend, scratch, &corr);
  else run_exact(X, TY, sigma2, w, backend, scratch, &corr);
  return corr;
}

void exp_nonpositive(const double* x, double* out, Eigen::Index n) { detail::kernels().exp(x, out, n); }

std::string estep_kernel_name() { return detail::kernels().name; }

}  // namespace vfreg::registration
