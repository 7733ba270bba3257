#include "vfreg/registration/estep.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "estep_kernels.hpp"
#include "for_each_range.hpp"

namespace vfreg::registration {
namespace {

using detail::for_each_range;
using detail::kMaxLanes;
using detail::kTileRows;
using Index = Eigen::Index;

constexpr double kFar = 1e100;          // padding centroids: their kernel value is exactly 0
constexpr double kGatherWorthIt = 0.6;  // truncate only when it keeps under this share of the pairs

// T(Y) by coordinate, padded to a multiple of the widest vector.
struct SoA {
  std::vector<double> x, y, z, a;
  Index M = 0, Mp = 0;
  SoA(const Points& TY, const Eigen::VectorXd* weights)
      : M(TY.rows()), Mp((TY.rows() + kMaxLanes - 1) / kMaxLanes * kMaxLanes) {
    x.assign(Mp, kFar), y.assign(Mp, kFar), z.assign(Mp, kFar), a.assign(Mp, 0.0);
    for (Index m = 0; m < M; ++m)
      x[m] = TY(m, 0), y[m] = TY(m, 1), z[m] = TY(m, 2), a[m] = weights ? (*weights)[m] : 1.0;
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

// Sums the per-thread accumulators into `out` (P1, PX, Np, log_denominators); with tracking,
// keeps the largest posterior per centroid.
void combine(const std::vector<const Accum*>& parts, Index M, EStepResult& out,
             Correspondences* corr) {
  out.P1.setZero(M);
  out.PX.setZero(M, 3);
  out.log_denominators = 0.0;
  if (corr) corr->index.setConstant(M, -1), corr->posterior.setZero(M);
  for (const Accum* part : parts) {
    const Accum& a = *part;
    for (Index m = 0; m < M; ++m) {
      out.P1[m] += a.p1[m];
      out.PX(m, 0) += a.pxx[m], out.PX(m, 1) += a.pxy[m], out.PX(m, 2) += a.pxz[m];
      if (corr && a.best_p[m] > corr->posterior[m])
        corr->posterior[m] = a.best_p[m], corr->index[m] = a.best_n[m];
    }
    out.log_denominators += a.log_sum;
  }
  out.Np = out.P1.sum();
}

void run_exact(const Points& X, const Points& TY, double sigma2, double w, Backend backend,
               EStepResult& out, Correspondences* corr, const Eigen::VectorXd* weights) {
  const Index M = TY.rows(), N = X.rows();
  const SoA soa(TY, weights);
  const detail::KernelSet& k = detail::kernels();
  const detail::TileInput in{soa.x.data(),
                             soa.y.data(),
                             soa.z.data(),
                             soa.a.data(),
                             soa.Mp,
                             -0.5 / sigma2,
                             outlier_constant(sigma2, w, M, N)};
  out.Pt1.resize(N);
  if (corr) corr->reverse.resize(N);
  const bool tracking = corr != nullptr;
  tbb::enumerable_thread_specific<Accum> locals([&] { return Accum(soa.Mp, tracking, true); });
  const Index tiles = (N + kTileRows - 1) / kTileRows;
  const Index grain = std::max<Index>(1, (1 << 18) / (kTileRows * soa.Mp));
  for_each_range(backend, tiles, grain, [&](Index t0, Index t1) {
    Accum& a = locals.local();
    const detail::TileAccum acc{a.p1.data(),
                                a.pxx.data(),
                                a.pxy.data(),
                                a.pxz.data(),
                                tracking ? a.best_p.data() : nullptr,
                                tracking ? a.best_n.data() : nullptr,
                                0};
    for (Index t = t0; t < t1; ++t) {
      const Index n0 = t * kTileRows, count = std::min<Index>(kTileRows, N - n0);
      detail::TileAccum at = acc;
      at.n0 = n0;
      (tracking ? k.tile_tracking : k.tile)(in, X.data() + 3 * n0, count, a.buf.data(), at,
                                            out.Pt1.data() + n0, &a.log_sum,
                                            tracking ? corr->reverse.data() + n0 : nullptr);
    }
  });
  std::vector<const Accum*> parts;
  for (const Accum& a : locals) parts.push_back(&a);
  combine(parts, M, out, corr);
  out.pairs = static_cast<long long>(M) * N;
  out.sigma2 = sigma2;
  out.truncated = false;
}

// Uniform grid of cell side ≥ r over X and T(Y): every centroid within r of an x lies in the 27
// cells around the x's cell. Each cell's x's run through the same vectorized tile kernel against
// the centroids gathered from those cells, so a truncated pair costs what an exact one does.
struct Grid {
  geometry::Vec3 lo;
  double h = 1.0;
  std::int64_t dims[3] = {1, 1, 1};

  Grid(const Points& A, const Points& B, double radius) {
    const Eigen::RowVector3d mn = A.colwise().minCoeff().cwiseMin(B.colwise().minCoeff());
    const Eigen::RowVector3d mx = A.colwise().maxCoeff().cwiseMax(B.colwise().maxCoeff());
    lo = mn.transpose();
    h = std::max(radius, (mx - mn).maxCoeff() / 1e6);
    for (int d = 0; d < 3; ++d) dims[d] = static_cast<std::int64_t>((mx[d] - mn[d]) / h) + 1;
  }
  std::int64_t coord(double v, int d) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((v - lo[d]) / h), 0, dims[d] - 1);
  }
  std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (i * dims[1] + j) * dims[2] + k;
  }
  std::int64_t key_of(const double* p) const {
    return key(coord(p[0], 0), coord(p[1], 1), coord(p[2], 2));
  }
};

// Points sorted by cell: cells[c] = {key, first, end} into order.
struct Buckets {
  std::vector<Index> order;
  std::vector<std::int64_t> keys;
  std::vector<Index> start;  // keys.size() + 1 offsets into order

  Buckets(const Points& P, const Grid& g) {
    std::vector<std::pair<std::int64_t, Index>> kv(static_cast<size_t>(P.rows()));
    for (Index i = 0; i < P.rows(); ++i) kv[i] = {g.key_of(P.data() + 3 * i), i};
    std::sort(kv.begin(), kv.end());
    order.resize(kv.size());
    for (size_t i = 0; i < kv.size(); ++i) {
      order[i] = kv[i].second;
      if (i == 0 || kv[i].first != kv[i - 1].first)
        keys.push_back(kv[i].first), start.push_back(static_cast<Index>(i));
    }
    start.push_back(static_cast<Index>(kv.size()));
  }
  // Range of `order` holding the points of the cells with keys in [k0, k1].
  std::pair<Index, Index> range(std::int64_t k0, std::int64_t k1) const {
    const auto first = std::lower_bound(keys.begin(), keys.end(), k0) - keys.begin();
    const auto end = std::upper_bound(keys.begin(), keys.end(), k1) - keys.begin();
    return {start[first], start[end]};
  }
};

void run_truncated(const Points& X, const Points& TY, double sigma2, double w, double epsilon,
                   Backend backend, EStepResult& out, Correspondences* corr,
                   const Eigen::VectorXd* weights) {
  const Index M = TY.rows(), N = X.rows();
  const double radius = std::sqrt(2.0 * sigma2 * std::log(1.0 / epsilon));
  const Grid grid(X, TY, radius);
  const Buckets ys(TY, grid), xs(X, grid);
  // The 3 × 3 runs of `order` (z-neighbours are consecutive keys) holding the centroids near a
  // cell.
  auto neighbour_runs = [&](std::int64_t key, auto&& visit) {
    const std::int64_t iz = key % grid.dims[2], iy = (key / grid.dims[2]) % grid.dims[1],
                       ix = key / (grid.dims[2] * grid.dims[1]);
    for (std::int64_t a = std::max<std::int64_t>(ix - 1, 0);
         a <= std::min(ix + 1, grid.dims[0] - 1); ++a) {
      for (std::int64_t b = std::max<std::int64_t>(iy - 1, 0);
           b <= std::min(iy + 1, grid.dims[1] - 1); ++b) {
        const auto [first, end] = ys.range(grid.key(a, b, std::max<std::int64_t>(iz - 1, 0)),
                                           grid.key(a, b, std::min(iz + 1, grid.dims[2] - 1)));
        visit(first, end);
      }
    }
  };
  // Where the cells are too coarse to skip much, the dense tiles are faster than gathering.
  double planned = 0.0;
  for (size_t cell = 0; cell < xs.keys.size(); ++cell) {
    Index gathered = 0;
    neighbour_runs(xs.keys[cell], [&](Index first, Index end) { gathered += end - first; });
    planned +=
        static_cast<double>(gathered) * static_cast<double>(xs.start[cell + 1] - xs.start[cell]);
  }
  if (planned > kGatherWorthIt * static_cast<double>(M) * static_cast<double>(N)) {
    run_exact(X, TY, sigma2, w, backend, out, corr, weights);
    return;
  }
  out.truncated = true;
  const detail::KernelSet& k = detail::kernels();
  const bool tracking = corr != nullptr;
  out.Pt1.resize(N);
  if (corr) corr->reverse.setConstant(N, -1);
  // Per thread: sums over all M, and the scratch of one cell (reused, so no allocation per cell).
  struct Local {
    explicit Local(Accum a) : sums(std::move(a)) {}
    Accum sums;
    std::vector<Index> gathered;
    std::vector<double> yx, yy, yz, ya, p1, pxx, pxy, pxz, buf, best_p, xbuf, pt1;
    std::vector<std::int32_t> best_n, reverse;
    long long pairs = 0;
  };
  tbb::enumerable_thread_specific<Local> locals([&] { return Local(Accum(M, tracking, false)); });
  const double c = outlier_constant(sigma2, w, M, N);
  const Index cells = static_cast<Index>(xs.keys.size());
  for_each_range(backend, cells, 8, [&](Index c0, Index c1) {
    Local& l = locals.local();
    for (Index cell = c0; cell < c1; ++cell) {
      l.gathered.clear();
      neighbour_runs(xs.keys[cell], [&](Index first, Index end) {
        for (Index i = first; i < end; ++i) l.gathered.push_back(ys.order[i]);
      });
      const Index G = static_cast<Index>(l.gathered.size());
      const Index x0 = xs.start[cell], nx = xs.start[cell + 1] - x0;
      if (G == 0) {  // only outliers here
        for (Index j = 0; j < nx; ++j) {
          out.Pt1[xs.order[x0 + j]] = 0.0;
          l.sums.log_sum += std::log(c > 0.0 ? c : 1e-300);
        }
        continue;
      }
      const Index Gp = (G + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
      l.yx.assign(Gp, kFar), l.yy.assign(Gp, kFar), l.yz.assign(Gp, kFar), l.ya.assign(Gp, 0.0);
      for (Index i = 0; i < G; ++i) {
        const Index m = l.gathered[i];
        l.yx[i] = TY(m, 0), l.yy[i] = TY(m, 1), l.yz[i] = TY(m, 2),
        l.ya[i] = weights ? (*weights)[m] : 1.0;
      }
      l.p1.assign(Gp, 0.0), l.pxx.assign(Gp, 0.0), l.pxy.assign(Gp, 0.0), l.pxz.assign(Gp, 0.0);
      l.buf.resize(kTileRows * Gp);
      if (tracking) l.best_p.assign(Gp, -1.0), l.best_n.assign(Gp, -1), l.reverse.resize(nx);
      l.xbuf.resize(3 * nx), l.pt1.resize(nx);
      for (Index j = 0; j < nx; ++j) {
        const Index n = xs.order[x0 + j];
        l.xbuf[3 * j] = X(n, 0), l.xbuf[3 * j + 1] = X(n, 1), l.xbuf[3 * j + 2] = X(n, 2);
      }
      const detail::TileInput in{
          l.yx.data(), l.yy.data(), l.yz.data(), l.ya.data(), Gp, -0.5 / sigma2, c};
      for (Index t = 0; t < nx; t += kTileRows) {
        const Index count = std::min<Index>(kTileRows, nx - t);
        const detail::TileAccum acc{l.p1.data(),
                                    l.pxx.data(),
                                    l.pxy.data(),
                                    l.pxz.data(),
                                    tracking ? l.best_p.data() : nullptr,
                                    tracking ? l.best_n.data() : nullptr,
                                    t};
        (tracking ? k.tile_tracking : k.tile)(in, l.xbuf.data() + 3 * t, count, l.buf.data(), acc,
                                              l.pt1.data() + t, &l.sums.log_sum,
                                              tracking ? l.reverse.data() + t : nullptr);
      }
      l.pairs += static_cast<long long>(G) * nx;
      for (Index i = 0; i < G; ++i) {
        const Index m = l.gathered[i];
        l.sums.p1[m] += l.p1[i];
        l.sums.pxx[m] += l.pxx[i], l.sums.pxy[m] += l.pxy[i], l.sums.pxz[m] += l.pxz[i];
        if (tracking && l.best_p[i] > l.sums.best_p[m]) {
          l.sums.best_p[m] = l.best_p[i],
          l.sums.best_n[m] = static_cast<std::int32_t>(xs.order[x0 + l.best_n[i]]);
        }
      }
      for (Index j = 0; j < nx; ++j) {
        const Index n = xs.order[x0 + j];
        out.Pt1[n] = l.pt1[j];
        if (tracking) corr->reverse[n] = static_cast<int>(l.gathered[l.reverse[j]]);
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

void estep_exact(const Points& X, const Points& TY, double sigma2, double w, Backend backend,
                 EStepResult& out, const Eigen::VectorXd* weights) {
  run_exact(X, TY, sigma2, w, backend, out, nullptr, weights);
}

void estep_truncated(const Points& X, const Points& TY, double sigma2, double w, double epsilon,
                     Backend backend, EStepResult& out, const Eigen::VectorXd* weights) {
  run_truncated(X, TY, sigma2, w, epsilon, backend, out, nullptr, weights);
}

Correspondences correspondences(const Points& X, const Points& TY, double sigma2, double w,
                                Backend backend, double epsilon, const Eigen::VectorXd* weights) {
  Correspondences corr;
  EStepResult scratch;
  if (epsilon > 0.0)
    run_truncated(X, TY, sigma2, w, epsilon, backend, scratch, &corr, weights);
  else
    run_exact(X, TY, sigma2, w, backend, scratch, &corr, weights);
  return corr;
}

void exp_nonpositive(const double* x, double* out, Eigen::Index n) {
  detail::kernels().exp(x, out, n);
}

std::string estep_kernel_name() {
  return detail::kernels().name;
}

}  // namespace vfreg::registration
