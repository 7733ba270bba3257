#include "vfreg/geometry/kdtree.hpp"

#include <algorithm>
#include <stdexcept>

namespace vfreg::geometry {

KdTree::KdTree(const Points& points, int leaf_size) : impl_(std::make_unique<Impl>()) {
  require_finite(points, "KdTree points");
  if (leaf_size < 1) throw std::invalid_argument("KdTree: leaf_size must be >= 1");
  impl_->adaptor.points = points;
  impl_->index = std::make_unique<Index>(
      3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(leaf_size)));
  if (points.rows() > 0) impl_->index->buildIndex();
}

KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;
KdTree::~KdTree() = default;

Eigen::Index KdTree::size() const {
  return impl_->adaptor.points.rows();
}
const Points& KdTree::points() const {
  return impl_->adaptor.points;
}

Neighbor KdTree::nearest(const Vec3& query) const {
  Neighbor n;
  if (size() == 0) return n;
  nanoflann::KNNResultSet<double, Eigen::Index> set(1);
  set.init(&n.index, &n.distance2);
  impl_->index->findNeighbors(set, query.data(), nanoflann::SearchParams());
  return n;
}

std::vector<Neighbor> KdTree::knn(const Vec3& query, int k) const {
  if (k <= 0 || size() == 0) return {};
  const size_t want = std::min<size_t>(static_cast<size_t>(k), static_cast<size_t>(size()));
  std::vector<Eigen::Index> idx(want);
  std::vector<double> d2(want);
  nanoflann::KNNResultSet<double, Eigen::Index> set(want);
  set.init(idx.data(), d2.data());
  impl_->index->findNeighbors(set, query.data(), nanoflann::SearchParams());
  std::vector<Neighbor> out(set.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = {idx[i], d2[i]};
  return out;
}

std::vector<Neighbor> KdTree::within(const Vec3& query, double radius) const {
  std::vector<Neighbor> out;
  for_each_within(query, radius, [&](Eigen::Index i, double d2) { out.push_back({i, d2}); });
  std::sort(out.begin(), out.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
  });
  return out;
}

}  // namespace vfreg::geometry
