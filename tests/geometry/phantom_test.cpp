#include "vfreg/phantom/phantom.hpp"

#include <gtest/gtest.h>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/polyline.hpp"

namespace vfreg::phantom {
namespace {

TEST(Phantom, IsDeterministicBySeed) {
  const Phantom a = make_phantom({.seed = 5}), b = make_phantom({.seed = 5}),
                c = make_phantom({.seed = 6});
  EXPECT_EQ(a.exploration.points, b.exploration.points);
  EXPECT_EQ(a.laser_scan.points, b.laser_scan.points);
  EXPECT_NE(a.exploration.points, c.exploration.points);
}

TEST(Phantom, GroundTruthIsConsistent) {
  PhantomOptions o;
  o.exploration_noise_mm = 0.0;
  o.laser_noise_mm = 0.0;
  o.digitizer_noise_mm = 0.0;
  const Phantom ph = make_phantom(o);
  // The model spans 80 × 60 mm and the curve lies on it.
  const Eigen::RowVector3d lo = ph.model.vertices.colwise().minCoeff(),
                           hi = ph.model.vertices.colwise().maxCoeff();
  EXPECT_NEAR(hi.x() - lo.x(), 80.0, 1e-9);
  EXPECT_NEAR(hi.y() - lo.y(), 60.0, 1e-9);
  const geometry::MeshClosestPoint model(ph.model);
  for (Eigen::Index i = 0; i < ph.curve_model.rows(); i += 50) {
    EXPECT_LT(std::abs(model.closest(ph.curve_model.row(i).transpose()).distance),
              0.05);  // within the facets' sag
  }
  // Laser scan and digitized curve are the undeformed phantom seen from the digitizer's frame.
  const geometry::Similarity back = ph.laser_from_model.inverse();
  for (Eigen::Index i = 0; i < ph.laser_scan.size(); i += 97) {
    EXPECT_LT(
        std::abs(model.closest(back.apply(Eigen::Vector3d(ph.laser_scan.points.row(i).transpose())))
                     .distance),
        1e-6);
  }
  const geometry::Points dig = back.apply(ph.curve_digitized);
  for (Eigen::Index i = 0; i < dig.rows(); ++i) {
    EXPECT_LT(geometry::closest_point_on_polyline(ph.curve_model, dig.row(i).transpose()).distance,
              1e-3);
  }
  // The exploration lies on the deformed surface; the deformed curve is the curve deformed.
  geometry::TriangleMesh deformed = ph.model;
  deformed.vertices = ph.deform(ph.model.vertices);
  deformed.vertex_normals.resize(0, 3);
  deformed.face_normals.resize(0, 3);
  const geometry::MeshClosestPoint moved(deformed);
  for (Eigen::Index i = 0; i < ph.exploration_inliers; i += 31) {
    const auto cp = moved.closest(ph.exploration.points.row(i).transpose());
    EXPECT_LT(std::abs(cp.distance), 0.05);
    EXPECT_GT(cp.normal.dot(ph.exploration.normals.row(i).transpose()),
              std::cos(0.2));  // contact normal ≈ surface normal
  }
  EXPECT_LT((ph.curve_deformed - ph.deform(ph.curve_model)).cwiseAbs().maxCoeff(), 1e-12);
  // The motion is as large as asked: 10 mm and 15° at the centre, plus the bend.
  EXPECT_NEAR(
      (ph.deform(Eigen::Vector3d(0, 0, ph.height(0, 0))) - Eigen::Vector3d(0, 0, ph.height(0, 0)))
          .norm(),
      10.0, 8.0);
}

TEST(Phantom, ExplorationIsPartialWithOutliers) {
  const Phantom ph = make_phantom();
  const double outliers = static_cast<double>(ph.exploration.size() - ph.exploration_inliers);
  EXPECT_NEAR(outliers / static_cast<double>(ph.exploration_inliers), 0.05, 0.005);
  EXPECT_EQ(ph.exploration.normals.rows(), ph.exploration.size());
}

TEST(Phantom, RejectsBadOptions) {
  EXPECT_THROW(make_phantom({.size_x_mm = 0}), std::invalid_argument);
  EXPECT_THROW(make_phantom({.laser_noise_mm = -1}), std::invalid_argument);
  EXPECT_THROW(make_phantom({.explore_x_mm = 200}), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::phantom
