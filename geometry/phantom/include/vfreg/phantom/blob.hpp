#pragma once
// A closed organ-like blob (80 × 56 × 30 mm) and a smooth known bend of a few millimetres: the
// known answer of the registration tests and of the whole-run scenarios in perf/.

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::phantom {

// An icosphere refined `subdivisions` times, stretched and skewed into the blob; normals computed.
geometry::TriangleMesh blob_mesh(int subdivisions);

// The bend: z += 3·sin(x/25) + 2·exp(−(x² + y²)/400), x += 1.5·cos(y/20) (mm).
geometry::Points bend_blob(const geometry::Points& points);

}  // namespace vfreg::phantom
