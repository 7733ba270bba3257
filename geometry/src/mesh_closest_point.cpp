#include "vfreg/geometry/mesh_closest_point.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace vfreg::geometry {
namespace {

constexpr int kLeafSize = 4;
constexpr int kMaxDepth = 128;

double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double& t) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                               Vec3& bary) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return bary = {1, 0, 0}, a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bary = {0, 1, 0}, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) {
    const double v = d1 / (d1 - d3);
    return bary = {1 - v, v, 0}, a + v * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return bary = {0, 0, 1}, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) {
    const double w = d2 / (d2 - d6);
    return bary = {1 - w, 0, w}, a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return bary = {0, 1 - w, w}, b + w * (c - b);
  }
  const double denom = va + vb + vc;
  if (denom > 0.0) {
    const double v = vb / denom, w = vc / denom;
    return bary = {1 - v - w, v, w}, a + ab * v + ac * w;
  }
  // Degenerate (zero-area) triangle: the closest of its three edges.
  double t = 0.0;
  Vec3 best = closest_on_segment(p, a, b, t);
  bary = {1 - t, t, 0};
  const Vec3 q1 = closest_on_segment(p, b, c, t);
  if ((q1 - p).squaredNorm() < (best - p).squaredNorm()) best = q1, bary = {0, 1 - t, t};
  const Vec3 q2 = closest_on_segment(p, c, a, t);
  if ((q2 - p).squaredNorm() < (best - p).squaredNorm()) best = q2, bary = {t, 0, 1 - t};
  return best;
}

MeshClosestPoint::MeshClosestPoint(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  require_valid(mesh_, "MeshClosestPoint mesh");
  TriangleMesh pseudo{mesh_.vertices, mesh_.faces, {}, {}};
  compute_normals(pseudo);
  pseudo_vertex_ = std::move(pseudo.vertex_normals);
  pseudo_face_ = std::move(pseudo.face_normals);
  if (mesh_.face_normals.rows() == 0) mesh_.face_normals = pseudo_face_;
  if (mesh_.vertex_normals.rows() == 0) mesh_.vertex_normals = pseudo_vertex_;

  // Edge pseudo-normal: the sum of the normals of the faces sharing the edge.
  const Eigen::Index F = mesh_.face_count();
  std::unordered_map<std::uint64_t, Vec3> edge_sum;
  edge_sum.reserve(static_cast<size_t>(3 * F));
  auto key = [](std::uint32_t i, std::uint32_t j) {
    return (static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j);
  };
  for (Eigen::Index f = 0; f < F; ++f) {
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] =
          edge_sum.try_emplace(key(mesh_.faces(f, k), mesh_.faces(f, (k + 1) % 3)), Vec3::Zero());
      it->second += pseudo_face_.row(f).transpose();
    }
  }
  pseudo_edge_.resize(3 * F, 3);
  for (Eigen::Index f = 0; f < F; ++f) {
    for (int k = 0; k < 3; ++k) {
      pseudo_edge_.row(3 * f + k) =
          edge_sum.at(key(mesh_.faces(f, k), mesh_.faces(f, (k + 1) % 3))).transpose();
    }
  }

  std::vector<Vec3> centroids(static_cast<size_t>(F));
  order_.resize(static_cast<size_t>(F));
  for (Eigen::Index f = 0; f < F; ++f) {
    centroids[f] = (mesh_.corner(f, 0) + mesh_.corner(f, 1) + mesh_.corner(f, 2)) / 3.0;
    order_[f] = static_cast<int>(f);
  }
  nodes_.reserve(static_cast<size_t>(2 * F / kLeafSize + 2));
  build(0, static_cast<int>(F), centroids);
}

int MeshClosestPoint::build(int begin, int end, std::vector<Vec3>& centroids) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = mesh_.corner(order_[i], k);
      lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    }
    clo = clo.cwiseMin(centroids[order_[i]]), chi = chi.cwiseMax(centroids[order_[i]]);
  }
  nodes_[id].lo = lo, nodes_[id].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[id].first = begin, nodes_[id].count = end - begin;
    return id;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[id].first = right;
  return id;
}

MeshPoint MeshClosestPoint::closest(const Vec3& q) const {
  MeshPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  // Stack of (node, squared distance to its box), nearer child on top.
  std::array<std::pair<int, double>, kMaxDepth> stack;
  int top = 0;
  stack[top++] = {0, box_distance2(q, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const auto [id, box_d2] = stack[--top];
    if (box_d2 >= best_d2) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int f = order_[i];
        Vec3 bary;
        const Vec3 c = closest_point_on_triangle(q, mesh_.corner(f, 0), mesh_.corner(f, 1),
                                                 mesh_.corner(f, 2), bary);
        const double d2 = (c - q).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best.point = c, best.face = f, best.barycentric = bary;
      }
      continue;
    }
    const int left = id + 1, right = node.first;
    const double dl = box_distance2(q, nodes_[left].lo, nodes_[left].hi);
    const double dr = box_distance2(q, nodes_[right].lo, nodes_[right].hi);
    if (top + 2 > kMaxDepth) continue;  // cannot happen for a median-split tree; never overflow
    if (dl <= dr) {
      stack[top++] = {right, dr};
      stack[top++] = {left, dl};
    } else {
      stack[top++] = {left, dl};
      stack[top++] = {right, dr};
    }
  }

  const Eigen::Index f = best.face;
  const Vec3& w = best.barycentric;
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < 3; ++k) n += w[k] * mesh_.vertex_normals.row(mesh_.faces(f, k)).transpose();
  best.normal = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3(mesh_.face_normals.row(f).transpose());

  // Sign from the pseudo-normal of the feature the point lies on (vertex, edge or face).
  Vec3 pseudo;
  const int zeros = (w[0] == 0.0) + (w[1] == 0.0) + (w[2] == 0.0);
  if (zeros == 2) {
    int k = 0;
    w.maxCoeff(&k);
    pseudo = pseudo_vertex_.row(mesh_.faces(f, k)).transpose();
  } else if (zeros == 1) {
    const int opposite = w[0] == 0.0 ? 0 : (w[1] == 0.0 ? 1 : 2);
    pseudo = pseudo_edge_.row(3 * f + (opposite + 1) % 3).transpose();
  } else {
    pseudo = pseudo_face_.row(f).transpose();
  }
  const double d = std::sqrt(best_d2);
  best.distance = (q - best.point).dot(pseudo) < 0.0 ? -d : d;
  return best;
}

}  // namespace vfreg::geometry
