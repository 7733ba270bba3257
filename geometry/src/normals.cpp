#include "vfreg/geometry/normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

namespace vfreg::geometry {

LocalPlane fit_plane(const Points& P, const std::vector<Neighbor>& nb) {
  LocalPlane plane;
  if (nb.empty()) return plane;
  Vec3 mean = Vec3::Zero();
  for (const Neighbor& b : nb) mean += P.row(b.index).transpose();
  mean /= static_cast<double>(nb.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const Neighbor& b : nb) {
    const Vec3 d = P.row(b.index).transpose() - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);  // eigenvalues ascending
  plane.normal = es.eigenvectors().col(0).normalized();
  plane.rms = std::sqrt(std::max(0.0, es.eigenvalues()[0]) / static_cast<double>(nb.size()));
  return plane;
}

Points estimate_normals(const Points& P, const NormalOptions& o) {
  if (P.rows() < 3) throw std::invalid_argument("estimate_normals: needs at least 3 points");
  if (o.neighbors < 3) throw std::invalid_argument("estimate_normals: neighbors must be >= 3");
  require_finite(P, "estimate_normals: points");
  const KdTree tree(P);
  const Eigen::Index n = P.rows();
  const int k = static_cast<int>(std::min<Eigen::Index>(o.neighbors, n));
  Points N(n, 3);
  std::vector<std::vector<Eigen::Index>> graph(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::vector<Neighbor> nb = tree.knn(P.row(i).transpose(), k);
    N.row(i) = fit_plane(P, nb).normal.transpose();
    for (const Neighbor& b : nb)
      if (b.index != i) {
        graph[i].push_back(b.index);
        graph[b.index].push_back(i);  // symmetric: kNN is not
      }
  }

  // The reference direction and the sign rule for the seeds.
  Vec3 toward = o.toward;
  const bool derived = toward.squaredNorm() == 0.0;
  const Eigen::RowVector3d centroid = P.colwise().mean();
  if (derived) {  // the set's own smallest principal axis
    std::vector<Neighbor> all(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)].index = i;
    toward = fit_plane(P, all).normal;
  }

  // Prim's tree over each connected part, orienting as it grows.
  std::vector<char> done(static_cast<std::size_t>(n), 0);
  using Item = std::pair<double, std::pair<Eigen::Index, Eigen::Index>>;  // weight, (to, from)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (;;) {
    Eigen::Index seed = -1;
    double best = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!done[i] && P.row(i).dot(toward.transpose()) > best) best = P.row(i).dot(toward.transpose()), seed = i;
    if (seed < 0) break;
    if (N.row(seed).dot(toward.transpose()) < 0.0) N.row(seed) *= -1.0;
    heap.push({0.0, {seed, seed}});
    while (!heap.empty()) {
      const auto [w, e] = heap.top();
      heap.pop();
      const auto [i, from] = e;
      if (done[i]) continue;
      done[i] = 1;
      if (i != from && N.row(i).dot(N.row(from)) < 0.0) N.row(i) *= -1.0;
      for (const Eigen::Index j : graph[i])
        if (!done[j]) heap.push({1.0 - std::abs(N.row(i).dot(N.row(j))), {j, i}});
    }
  }
  if (derived) {  // most normals away from the centroid
    double away = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) away += (P.row(i) - centroid).dot(N.row(i)) > 0.0 ? 1 : -1;
    if (away < 0.0) N *= -1.0;
  }
  return N;
}

}  // namespace vfreg::geometry
