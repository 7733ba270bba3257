// The fused E-step tile, compiled once per instruction set (estep_kernel_*.cpp define
// VFREG_KERNEL_NS and VFREG_LANES, and their flags). GCC vector extensions, no intrinsics.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "estep_kernels.hpp"

namespace vfreg::registration::detail::VFREG_KERNEL_NS {
namespace {

constexpr int W = VFREG_LANES;
using vd = double __attribute__((vector_size(W * 8)));
using vi = std::int64_t __attribute__((vector_size(W * 8)));

inline vd splat(double x) {
  return vd{} + x;
}
inline vd load(const double* p) {
  vd v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, vd v) {
  std::memcpy(p, &v, sizeof v);
}
inline double hsum(vd v) {
  double s = 0.0;
  for (int i = 0; i < W; ++i) s += v[i];
  return s;
}

// exp(x), x ≤ 0: x = n·ln2 + r, |r| ≤ ln2/2; e^r by its degree-11 Taylor polynomial (truncation
// < 7e-15 relative), times 2^n built in the exponent bits. Below −708 the result is 0.
inline vd exp_neg(vd x) {
  const vd magic = splat(0x1.8p52);
  x = x < -708.0 ? splat(-708.0) : x;
  const vd t = x * 1.4426950408889634 + magic;
  const vd n = t - magic;
  vd r = x - n * 0.693147180559945286226764;
  r = r - n * 2.319046813846299558e-17;
  vd p = splat(1.0 / 39916800.0);
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const vi bits = ((vi)t - (vi)magic + 1023) << 52;
  const vd scale = (vd)bits;
  return x <= -708.0 ? splat(0.0) : p * scale;
}

template <bool Track>
void tile(const TileInput& in, const double* x, std::int64_t count, double* buf,
          const TileAccum& acc, double* pt1, double* log_sum, std::int32_t* reverse) {
  constexpr int B = kTileRows;
  const std::int64_t Mp = in.Mp;
  double xs[B][3] = {}, den[B] = {};
  for (std::int64_t j = 0; j < count; ++j) {
    for (int d = 0; d < 3; ++d) xs[j][d] = x[3 * j + d];
  }
  // Pass 1: kernel values into the tile buffer, and each x's denominator.
  vd dsum[B];
  for (int j = 0; j < B; ++j) dsum[j] = splat(0.0);
  std::int64_t best_m[B] = {};
  double best_k[B] = {};
  for (std::int64_t i = 0; i < Mp; i += W) {
    const vd yx = load(in.yx + i), yy = load(in.yy + i), yz = load(in.yz + i), a = load(in.a + i);
    for (int j = 0; j < B; ++j) {
      const vd dx = yx - xs[j][0], dy = yy - xs[j][1], dz = yz - xs[j][2];
      const vd k = a * exp_neg((dx * dx + dy * dy + dz * dz) * in.neg_half_inv_s2);
      store(buf + j * Mp + i, k);
      dsum[j] += k;
      if constexpr (Track) {
        for (int l = 0; l < W; ++l) {
          if (k[l] > best_k[j]) best_k[j] = k[l], best_m[j] = i + l;
        }
      }
    }
  }
  double a[B], bx[B], by[B], bz[B];
  for (int j = 0; j < B; ++j) {
    den[j] = hsum(dsum[j]);
    const double d = den[j] + in.c;
    const double inv = j < count && d > 0.0 ? 1.0 / d : 0.0;
    a[j] = inv, bx[j] = inv * xs[j][0], by[j] = inv * xs[j][1], bz[j] = inv * xs[j][2];
    if (j < count) {
      pt1[j] = den[j] * inv;
      *log_sum += std::log(d);
      if constexpr (Track) reverse[j] = static_cast<std::int32_t>(best_m[j]);
    }
  }
  // Pass 2: P_mn = k_mn / d_n summed into P1 and PX (rows past `count` have weight 0).
  for (std::int64_t i = 0; i < Mp; i += W) {
    vd p1 = load(acc.p1 + i), px = load(acc.pxx + i), py = load(acc.pxy + i),
       pz = load(acc.pxz + i);
    for (int j = 0; j < B; ++j) {
      const vd k = load(buf + j * Mp + i);
      p1 += k * a[j];
      px += k * bx[j];
      py += k * by[j];
      pz += k * bz[j];
      if constexpr (Track) {
        for (int l = 0; l < W; ++l) {
          const double p = k[l] * a[j];
          if (j < count && p > acc.best_p[i + l])
            acc.best_p[i + l] = p, acc.best_n[i + l] = acc.n0 + j;
        }
      }
    }
    store(acc.p1 + i, p1), store(acc.pxx + i, px), store(acc.pxy + i, py), store(acc.pxz + i, pz);
  }
}

void exp_array(const double* x, double* out, std::int64_t n) {
  std::int64_t i = 0;
  for (; i + W <= n; i += W) store(out + i, exp_neg(load(x + i)));
  if (i < n) {
    double tmp[W];
    for (int l = 0; l < W; ++l) tmp[l] = i + l < n ? x[i + l] : 0.0;
    const vd r = exp_neg(load(tmp));
    for (std::int64_t l = 0; i + l < n; ++l) out[i + l] = r[l];
  }
}

}  // namespace

const KernelSet& kernel_set() {
  static const KernelSet set{&tile<false>, &tile<true>, &exp_array, W, VFREG_KERNEL_NAME};
  return set;
}

}  // namespace vfreg::registration::detail::VFREG_KERNEL_NS
