#pragma once
// Normals for point sets that come without them (a bare .txt / .xyz model or scan): the plane
// fitted to each point's k nearest neighbours (the smallest principal axis of their covariance,
// Hoppe et al. 1992), then one orientation for the whole set, propagated from a seed across the
// neighbour graph along its minimum spanning tree (weights 1 − |n_i·n_j|, so the propagation
// crosses flat regions before creased ones) and flipped where a neighbour disagrees.

#include <vector>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

struct NormalOptions {
  int neighbors = 12;  // k of the local plane fit (the point itself included)
  // The side the normals face: each connected part of the neighbour graph is seeded at its point
  // farthest along `toward` (the normal there made to point along it). Zero: the set's own
  // smallest principal axis, signed so that most normals point away from the centroid.
  Vec3 toward = Vec3::Zero();
};

// The least-squares plane through some of `points` (a neighbourhood): its unit normal (sign
// arbitrary) and the RMS distance of those points to it.
struct LocalPlane {
  Vec3 normal = Vec3::UnitZ();
  double rms = 0.0;
};
LocalPlane fit_plane(const Points& points, const std::vector<Neighbor>& neighborhood);

// Unit normals, one per point. Throws std::invalid_argument for fewer than 3 points, NaN/Inf
// coordinates, or neighbors < 3.
Points estimate_normals(const Points& points, const NormalOptions& options = {});

}  // namespace vfreg::geometry
