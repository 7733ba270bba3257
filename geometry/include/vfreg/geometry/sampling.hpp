#pragma once
// Area-weighted surface sampling of a mesh (P_a of section 4.1), deterministic by seed.

#include <cstdint>

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::geometry {

enum class SamplingMethod {
  random,  // independent, area-weighted: uniform in expectation, clumpy in detail
  even,    // blue noise: area-weighted candidates thinned by weighted sample elimination (Yuksel
           // 2015)
};

struct SurfaceSamplingOptions {
  Eigen::Index count = 0;  // number of points; 0: derive it from `spacing`
  double spacing = 0.0;    // mean spacing between neighbours (mesh units), used when count = 0
  std::uint64_t seed = 1;  // same seed, same mesh: same points
  SamplingMethod method = SamplingMethod::even;
  double oversampling = 5.0;  // candidates per output point for `even`
};

// Points on the surface, each with the normal interpolated from the vertex normals.
// Throws std::invalid_argument for an invalid mesh, zero area, or neither count nor spacing.
PointSet sample_surface(const TriangleMesh& mesh, const SurfaceSamplingOptions& options);

}  // namespace vfreg::geometry
