#pragma once
// The default scan region: where the tissue is, seen from above, kept a margin inside its rim.
// The XY bounding box of a rotated or bent patch has corners with no tissue under them, and a
// probe sent down there meets the rim from the side; the raster covers the footprint instead.

#include "vfreg/geometry/mesh.hpp"

namespace vfreg::robot::app {

// Vertices (the mesh's own frame, its units) whose XY distance to every rim vertex (on an edge
// with one face) is at least `margin`; the first row is the one nearest the footprint's lower-left
// corner (the raster's start). Empty when the margin leaves nothing.
geometry::Points footprint_inside(const geometry::TriangleMesh& mesh, double margin);

}  // namespace vfreg::robot::app
