#include "vfreg/geometry/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>
#include <stdexcept>
#include <vector>

#include "vfreg/geometry/kdtree.hpp"

namespace vfreg::geometry {
namespace {

constexpr Eigen::Index kMaxSamples = 50'000'000;

// Uniform double in [0, 1) from the top 53 bits: the same on every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

PointSet sample_random(const TriangleMesh& mesh, Eigen::Index count, std::uint64_t seed) {
  std::vector<double> cdf(static_cast<size_t>(mesh.face_count()));
  double total = 0.0;
  for (Eigen::Index f = 0; f < mesh.face_count(); ++f) cdf[f] = total += face_area(mesh, f);
  std::mt19937_64 rng(seed);
  PointSet out;
  out.points.resize(count, 3);
  out.normals.resize(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) {
    const double u = uniform01(rng) * total;
    const auto f = std::min<Eigen::Index>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin(),
                                          mesh.face_count() - 1);
    const double r1 = std::sqrt(uniform01(rng)), r2 = uniform01(rng);
    const Vec3 w(1.0 - r1, r1 * (1.0 - r2), r1 * r2);  // uniform barycentrics
    Vec3 p = Vec3::Zero(), n = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      p += w[k] * mesh.corner(f, k);
      n += w[k] * mesh.vertex_normals.row(mesh.faces(f, k)).transpose();
    }
    if (n.norm() == 0.0) n = mesh.face_normals.row(f).transpose();
    out.points.row(i) = p.transpose();
    out.normals.row(i) = n.normalized().transpose();
  }
  return out;
}

// Weighted sample elimination (Yuksel, "Sample Elimination for Generating Poisson Disk Sample
// Sets", 2015): repeatedly drop the candidate most crowded by its neighbours.
PointSet eliminate(const PointSet& candidates, Eigen::Index count, double area) {
  const Eigen::Index m = candidates.size();
  const double r_max = std::sqrt(area / (2.0 * std::sqrt(3.0) * static_cast<double>(count)));
  const double ratio = static_cast<double>(count) / static_cast<double>(m);
  const double r_min = r_max * (1.0 - std::pow(ratio, 1.5)) * 0.65;
  const double reach = 2.0 * r_max;
  auto weight = [&](double d2) {
    const double d = std::max(std::sqrt(d2), 2.0 * r_min);
    return std::pow(1.0 - d / reach, 8.0);
  };
  const KdTree tree(candidates.points);
  std::vector<double> w(static_cast<size_t>(m), 0.0);
  std::vector<char> alive(static_cast<size_t>(m), 1);
  for (Eigen::Index i = 0; i < m; ++i) {
    tree.for_each_within(candidates.points.row(i).transpose(), reach,
                         [&](Eigen::Index j, double d2) {
                           if (j != i) w[i] += weight(d2);
                         });
  }
  using Entry = std::pair<double, Eigen::Index>;
  std::priority_queue<Entry> heap;
  for (Eigen::Index i = 0; i < m; ++i) heap.push({w[i], i});
  for (Eigen::Index left = m; left > count;) {
    const auto [wi, i] = heap.top();
    heap.pop();
    if (!alive[i] || wi != w[i]) continue;  // stale entry: weights only fall
    alive[i] = 0;
    --left;
    tree.for_each_within(candidates.points.row(i).transpose(), reach,
                         [&](Eigen::Index j, double d2) {
                           if (j == i || !alive[j]) return;
                           w[j] -= weight(d2);
                           heap.push({w[j], j});
                         });
  }
  PointSet out;
  out.points.resize(count, 3);
  out.normals.resize(count, 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!alive[i]) continue;
    out.points.row(k) = candidates.points.row(i);
    out.normals.row(k++) = candidates.normals.row(i);
  }
  return out;
}

}  // namespace

PointSet sample_surface(const TriangleMesh& input, const SurfaceSamplingOptions& o) {
  require_valid(input, "sample_surface mesh");
  TriangleMesh mesh = input;
  if (mesh.vertex_normals.rows() == 0 || mesh.face_normals.rows() == 0) compute_normals(mesh);
  const double area = surface_area(mesh);
  if (!(area > 0.0)) throw std::invalid_argument("sample_surface: the mesh has zero area");
  Eigen::Index count = o.count;
  if (count == 0) {
    if (!(o.spacing > 0.0) || !std::isfinite(o.spacing)) {
      throw std::invalid_argument("sample_surface: give a count > 0 or a spacing > 0");
    }
    const double c = std::round(area / (0.5 * std::sqrt(3.0) * o.spacing * o.spacing));
    count = static_cast<Eigen::Index>(std::min(c, static_cast<double>(kMaxSamples) + 1.0));
  }
  if (count < 1 || count > kMaxSamples) {
    throw std::invalid_argument("sample_surface: the count must be in 1.." +
                                std::to_string(kMaxSamples) + ", got " + std::to_string(count));
  }
  if (o.method == SamplingMethod::random) return sample_random(mesh, count, o.seed);
  if (!(o.oversampling >= 1.0) || o.oversampling > 100.0) {
    throw std::invalid_argument("sample_surface: oversampling must be in [1, 100]");
  }
  const auto m = static_cast<Eigen::Index>(std::ceil(o.oversampling * static_cast<double>(count)));
  return eliminate(sample_random(mesh, m, o.seed), count, area);
}

}  // namespace vfreg::geometry
