#pragma once
// Internal: the per-instruction-set E-step tile kernels and their runtime choice.

#include <cstdint>

namespace vfreg::registration::detail {

constexpr int kTileRows = 8;  // x points per tile; the tile buffer holds kTileRows × Mp doubles
constexpr int kMaxLanes = 8;  // Mp (padded M) is a multiple of this

struct TileInput {
  const double *yx, *yy, *yz;  // T(Y) by coordinate, padded to Mp with far-away points
  const double* a;             // per-centroid weight (mixing proportion × M), padded with 0
  std::int64_t Mp;
  double neg_half_inv_s2;  // −1 / (2σ²)
  double c;                // outlier constant
};

struct TileAccum {
  double *p1, *pxx, *pxy, *pxz;  // Mp each
  double* best_p;                // Mp, only for correspondence tracking
  std::int32_t* best_n;          // Mp, only for correspondence tracking
  std::int64_t n0;               // index of the tile's first x
};

using TileFn = void (*)(const TileInput&, const double* x, std::int64_t count, double* buf,
                        const TileAccum&, double* pt1, double* log_sum, std::int32_t* reverse);
using ExpFn = void (*)(const double* x, double* out, std::int64_t n);

struct KernelSet {
  TileFn tile;
  TileFn tile_tracking;
  ExpFn exp;
  int lanes;
  const char* name;
};

// The widest kernel set this CPU runs.
const KernelSet& kernels();

namespace generic {
const KernelSet& kernel_set();
}
namespace avx2 {
const KernelSet& kernel_set();
}
namespace avx512 {
const KernelSet& kernel_set();
}

}  // namespace vfreg::registration::detail
