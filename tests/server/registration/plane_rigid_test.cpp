// The point-to-plane refinement of rigid CPD: a known motion found from exact targets on a curved
// surface, a plane's sliding directions left where they start, and bad normals refused.

#include <gtest/gtest.h>

#include <cmath>

#include "procrustes.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

// A grid over a surface z = f(x, y) with its unit normals; `bumpy` a smooth hill with a saddle in
// it (curved both ways, so that a rigid motion is pinned), else the plane z = 0.
struct Surface {
  Points points, normals;
};
Surface grid(bool bumpy) {
  Surface s;
  const int n = 21;
  s.points.resize(n * n, 3), s.normals.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * j / (n - 1);
      const double k = bumpy ? 0.4 : 0.0;  // z = k·exp(−x² − 2y²) + k·x·y/2
      const double e = std::exp(-x * x - 2 * y * y);
      const double z = k * e + 0.5 * k * x * y;
      const double fx = -2 * x * k * e + 0.5 * k * y, fy = -4 * y * k * e + 0.5 * k * x;
      s.points.row(i * n + j) << x, y, z;
      s.normals.row(i * n + j) = Eigen::RowVector3d(-fx, -fy, 1.0).normalized();
    }
  return s;
}

// Posteriors that pair each centroid with one target, weight 1.
EStepResult exact(const Points& targets) {
  EStepResult e;
  e.P1 = Eigen::VectorXd::Ones(targets.rows());
  e.Pt1 = e.P1;
  e.PX = targets;
  e.Np = static_cast<double>(targets.rows());
  return e;
}

TEST(PlaneRefine, FindsAKnownMotionFromExactTargetsOnACurvedSurface) {
  const Surface s = grid(true);
  geometry::Similarity truth;
  truth.R = geometry::rotation_about({0.3, -1.0, 0.6}, 0.05);
  truth.t = {0.04, -0.03, 0.02};
  const geometry::Similarity found = detail::plane_refine(exact(truth.apply(s.points)), s.points,
                                                          s.normals, {}, 30, 1e-9);
  EXPECT_LT((found.R - truth.R).norm(), 1e-7);
  EXPECT_LT((found.t - truth.t).norm(), 1e-7);
  EXPECT_EQ(found.s, 1.0);
  // The normals' sign does not matter.
  const geometry::Similarity flipped = detail::plane_refine(
      exact(truth.apply(s.points)), s.points, Points(-s.normals), {}, 30, 1e-9);
  EXPECT_LT((flipped.R - truth.R).norm(), 1e-7);
}

TEST(PlaneRefine, LeavesWhatAPlaneCannotPinWhereItStarts) {
  const Surface s = grid(false);
  geometry::Similarity moved;  // a slide along the plane, a turn in it, and a lift off it
  moved.R = geometry::rotation_about({0, 0, 1}, 0.1);
  moved.t = {0.3, -0.2, 0.05};
  const geometry::Similarity found = detail::plane_refine(exact(moved.apply(s.points)), s.points,
                                                          s.normals, {});
  EXPECT_NEAR(found.t.z(), 0.05, 1e-6);               // the lift is fitted
  EXPECT_LT(found.t.head<2>().norm(), 1e-9);           // the slide is not seen
  EXPECT_LT((found.R - geometry::Mat3::Identity()).norm(), 1e-9);
  // No weight, or no usable normal anywhere: the start as it was.
  EStepResult none = exact(s.points);
  none.P1.setZero();
  EXPECT_EQ(detail::plane_refine(none, s.points, s.normals, moved).t, moved.t);
  EXPECT_EQ(detail::plane_refine(exact(s.points), s.points, Points(0.1 * s.normals), moved).t, moved.t);
}

TEST(RigidToPlanes, RecoversAKnownPoseAndRefusesBadNormals) {
  const Surface s = grid(true);
  Points Y = 20.0 * s.points;  // 40 mm across
  geometry::Similarity truth;
  truth.R = geometry::rotation_about({0.2, 0.1, 1.0}, 0.15);
  truth.t = {3.0, -2.0, 1.0};
  RigidOptions o;
  o.w = 0.0;
  o.moving_normals = s.normals;
  o.tolerance = 1e-10;
  const RegistrationResult r = register_rigid(truth.apply(Y), Y, o);
  const auto& S = std::get<RigidStage>(r.transform.stages().at(0)).similarity;
  EXPECT_LT((S.R - truth.R).norm(), 1e-4);
  EXPECT_LT((S.t - truth.t).norm(), 1e-3);
  EXPECT_LT((r.transform.apply(Y) - r.moved).cwiseAbs().maxCoeff(), 1e-9);

  RigidOptions bad = o;
  bad.moving_normals = s.normals.topRows(10);
  try {
    register_rigid(truth.apply(Y), Y, bad);
    ADD_FAILURE() << "mismatched normals accepted";
  } catch (const RegistrationError& e) {
    EXPECT_EQ(e.kind(), RegistrationError::Kind::invalid_input);
    EXPECT_NE(std::string(e.what()).find("10 moving normals for 441"), std::string::npos) << e.what();
  }
  bad.moving_normals = s.normals;
  bad.moving_normals(7, 1) = std::nan("");
  EXPECT_THROW(register_rigid(truth.apply(Y), Y, bad), RegistrationError);
}

}  // namespace
}  // namespace vfreg::registration
