#pragma once
// A kd-tree over a 3-D point set (nanoflann). Built once; queries are const and thread-safe.

#include <memory>
#include <nanoflann.hpp>
#include <vector>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

struct Neighbor {
  Eigen::Index index = -1;
  double distance2 = 0.0;  // squared Euclidean distance
};

class KdTree {
 public:
  // Copies the points. Throws std::invalid_argument for NaN/Inf rows; an empty set is allowed
  // (every query then finds nothing).
  explicit KdTree(const Points& points, int leaf_size = 16);
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  ~KdTree();

  Eigen::Index size() const;
  const Points& points() const;

  // Nearest point, or index -1 when the tree is empty.
  Neighbor nearest(const Vec3& query) const;
  // Up to k nearest, closest first.
  std::vector<Neighbor> knn(const Vec3& query, int k) const;
  // Every point with distance < radius, closest first.
  std::vector<Neighbor> within(const Vec3& query, double radius) const;

  // Calls visit(index, distance2) for every point with distance < radius, in no order, without
  // allocating (for hot loops such as the truncated E-step).
  template <class Visit>
  void for_each_within(const Vec3& query, double radius, Visit&& visit) const;

 private:
  struct Adaptor {
    Points points;
    size_t kdtree_get_point_count() const { return static_cast<size_t>(points.rows()); }
    double kdtree_get_pt(size_t i, size_t d) const {
      return points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                    Adaptor, 3, Eigen::Index>;

  template <class Visit>
  struct CallbackSet {
    double radius2;
    Visit* visit;
    size_t count = 0;
    void init() {}
    size_t size() const { return count; }
    bool full() const { return true; }
    double worstDist() const { return radius2; }
    bool addPoint(double d2, Eigen::Index i) {
      if (d2 < radius2) {
        ++count;
        (*visit)(i, d2);
      }
      return true;
    }
  };

  struct Impl {
    Adaptor adaptor;
    std::unique_ptr<Index> index;
  };
  std::unique_ptr<Impl> impl_;
};

template <class Visit>
void KdTree::for_each_within(const Vec3& query, double radius, Visit&& visit) const {
  if (impl_->adaptor.points.rows() == 0 || !(radius > 0.0)) return;
  CallbackSet<std::remove_reference_t<Visit>> set{radius * radius, &visit};
  impl_->index->findNeighbors(set, query.data(), nanoflann::SearchParams(32, 0.0f, false));
}

}  // namespace vfreg::geometry
