#pragma once
// A test set for the global start and the fit check: a scan of one flank of the blob phantom
// moved by a known rigid motion, on which plain rigid CPD settles in a wrong basin.

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "vfreg/geometry/sampling.hpp"
#include "vfreg/geometry/transform.hpp"
#include "vfreg/phantom/blob.hpp"

namespace vfreg::registration {

using geometry::Points;
using geometry::PointSet;

// The blob (80 × 56 × 30 mm) sampled as the model, and a scan of its +y flank (normals within 60°
// of +y) moved by `truth`, with 0.1 mm noise.
struct Flank {
  geometry::Similarity truth;
  PointSet model, scan;
  Points covered_truth;  // the flank's model points where the truth puts them
  std::vector<Eigen::Index> covered;

  explicit Flank(double turn_deg = 12.0, const geometry::Vec3& axis = {0.3, -0.2, 1.0}) {
    const geometry::TriangleMesh mesh = phantom::blob_mesh(5);
    model = geometry::sample_surface(mesh, {.count = 5000, .seed = 7});
    const PointSet dense = geometry::sample_surface(mesh, {.count = 12000, .seed = 8});
    truth.R = geometry::rotation_about(axis, turn_deg * std::numbers::pi / 180.0);
    truth.t = geometry::Vec3(0.8, -0.5, 0.33).normalized() * 13.0;
    std::vector<Eigen::Index> rows;
    for (Eigen::Index i = 0; i < dense.size(); ++i)
      if (dense.normals(i, 1) > 0.5) rows.push_back(i);
    scan.points.resize(static_cast<Eigen::Index>(rows.size()), 3);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.1);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const geometry::Vec3 p = truth.apply(geometry::Vec3(dense.points.row(rows[i]).transpose()));
      scan.points.row(static_cast<Eigen::Index>(i)) << p.x() + noise(rng), p.y() + noise(rng),
          p.z() + noise(rng);
    }
    for (Eigen::Index i = 0; i < model.size(); ++i)
      if (model.normals(i, 1) > 0.5) covered.push_back(i);
    covered_truth = truth.apply(model.points);
  }
  // RMS over the flank's model points of where `moved` puts them against the truth.
  double covered_rms(const Points& moved) const {
    double sq = 0;
    for (const Eigen::Index i : covered) sq += (moved.row(i) - covered_truth.row(i)).squaredNorm();
    return std::sqrt(sq / static_cast<double>(covered.size()));
  }
};

}  // namespace vfreg::registration
