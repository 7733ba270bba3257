// Algorithm 1 per component and sign, the projections of eq. 1, and the VF frames of section 2.3
// on a plane and a sphere, against hand-computed answers.

#include <gtest/gtest.h>

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/control/projection.hpp"
#include "vfreg/robot/control/vf_frames.hpp"
#include "vfreg/robot/control/vf_law.hpp"

namespace vfreg::robot {
namespace {

ImpedanceSpec gains() {
  ImpedanceSpec s;
  s.enabled = true;
  s.k_pos = Vec3(-100, -200, -300);
  s.k_neg = Vec3(-400, -500, -600);
  s.b_pos = Vec3(-1, -2, -3);
  s.b_neg = Vec3(-4, -5, -6);
  s.a_pos = Vec3(0.1, 0.2, 0.3);
  s.a_neg = Vec3(0.4, 0.5, 0.6);
  return s;
}

TEST(Algorithm1, EachComponentUsesTheGainsOfItsErrorSign) {
  const ImpedanceSpec s = gains();
  // e = (+0.01, −0.02, +0.03), v = (0.1, 0.2, −0.3), {C} = base frame.
  const Vec3 f = vf_force(s, Vec3(0.01, -0.02, 0.03), Vec3(0.1, 0.2, -0.3));
  EXPECT_NEAR(f.x(), 0.1 + -100 * 0.01 + -1 * 0.1, 1e-12);   // + side
  EXPECT_NEAR(f.y(), 0.5 + -500 * -0.02 + -5 * 0.2, 1e-12);  // − side
  EXPECT_NEAR(f.z(), 0.3 + -300 * 0.03 + -3 * -0.3, 1e-12);  // + side
  // e_i = 0 takes the − side (Algorithm 1: "if e_i ≤ 0").
  EXPECT_NEAR(vf_force(s, Vec3::Zero(), Vec3::Zero()).x(), 0.4, 1e-12);
}

TEST(Algorithm1, WorksInTheComplianceFrameAndReturnsBaseFrameForce) {
  ImpedanceSpec s;
  s.enabled = true;
  s.R_c = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();  // x_c = y, y_c = −x
  s.p_c = Vec3(1, 2, 3);
  s.k_neg.x() = -1000.0;  // a wall on the −x_c side
  // p − p_c = (0, −0.01, 0) in the base: e = R_cᵀ(p − p_c) = (−0.01, 0, 0) in {C}.
  const Vec3 f = vf_force(s, Vec3(1, 2 - 0.01, 3), Vec3::Zero());
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(f.y(), 10.0, 1e-9);  // g_x = −1000·(−0.01) = 10 along x_c = base +y
  EXPECT_NEAR(f.z(), 0.0, 1e-12);
  s.enabled = false;
  EXPECT_EQ(vf_force(s, Vec3(1, 1.9, 3), Vec3::Zero()), Vec3::Zero());
  // Combinations add.
  ImpedanceSpec t = gains();
  s.enabled = true;
  const std::array<ImpedanceSpec, 2> both = {s, t};
  const Vec3 p(0.5, 1.5, 2.0), v(0.1, 0, 0);
  EXPECT_TRUE(vf_force_sum(both, p, v).isApprox(vf_force(s, p, v) + vf_force(t, p, v)));
  // NaN in: zero out, never NaN.
  EXPECT_EQ(vf_force(t, Vec3(NAN, 0, 0), v), Vec3::Zero());
}

TEST(Projections, IdempotentComplementaryAndKeepN) {
  Eigen::Matrix<double, 3, 1> n(0.3, -0.4, 0.86);
  Eigen::Matrix<double, 3, 2> N;
  N << 1, 0.2, 0.5, -1, 0.1, 0.3;
  const Mat3 O1 = force_projection<3, 1>(n), O2 = force_projection<3, 2>(N);
  for (const Mat3& O : {O1, O2}) {
    EXPECT_TRUE((O * O).isApprox(O, 1e-12));        // idempotent
    EXPECT_TRUE(O.isApprox(O.transpose(), 1e-12));  // orthogonal projection
    const Mat3 Ob = Mat3::Identity() - O;
    EXPECT_LT((O * Ob).norm(), 1e-12);  // complementary
  }
  EXPECT_TRUE((O1 * n).isApprox(n, 1e-12));  // Ω·N = N
  EXPECT_TRUE((O2 * N).isApprox(N, 1e-12));
  EXPECT_LT((motion_projection<3, 2>(N) * N).norm(), 1e-12);
  EXPECT_TRUE(force_projection(Vec3(n)).isApprox(O1, 1e-12));  // r = 1 shortcut
  EXPECT_NEAR(O1.trace(), 1.0, 1e-12);                         // rank r
  EXPECT_NEAR(O2.trace(), 2.0, 1e-12);
  EXPECT_EQ(force_projection(Vec3::Zero()), Mat3::Zero());
}

TEST(VfFrames, SurfaceFollowingOnAPlane) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 0.1;
  o.cells_x = o.cells_y = 10;
  const geometry::MeshClosestPoint plane(
      geometry::make_height_field([](double, double) { return 0.0; }, o));
  SurfaceFollowingOptions so;
  so.stiffness_N_m = 1000.0;
  const ImpedanceSpec s = surface_following(plane, Vec3(0.01, 0.02, -0.002), so);
  ASSERT_TRUE(s.enabled);
  EXPECT_TRUE(s.p_c.isApprox(Vec3(0.01, 0.02, 0.0), 1e-12));
  EXPECT_TRUE(s.R_c.col(2).isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_NEAR(s.R_c.determinant(), 1.0, 1e-12);
  // 2 mm below: pushed up with 1000 N/m; above: nothing; sideways: free.
  EXPECT_TRUE(vf_force(s, Vec3(0.01, 0.02, -0.002), Vec3::Zero()).isApprox(Vec3(0, 0, 2.0), 1e-9));
  const ImpedanceSpec above = surface_following(plane, Vec3(0.0, 0.0, 0.003), so);
  EXPECT_EQ(vf_force(above, Vec3(0.0, 0.0, 0.003), Vec3(0.1, 0.1, -0.1)), Vec3::Zero());
}

TEST(VfFrames, SurfaceFollowingOnASphere) {
  const geometry::MeshClosestPoint sphere(geometry::make_icosphere(0.05, 5));
  const Vec3 dir = Vec3(1, 2, 2).normalized();
  const Vec3 p = dir * 0.048;  // 2 mm inside
  const ImpedanceSpec s = surface_following(sphere, p);
  ASSERT_TRUE(s.enabled);
  EXPECT_LT((s.p_c - dir * 0.05).norm(), 2e-4);  // on the (faceted) sphere
  EXPECT_GT(s.R_c.col(2).dot(dir), 0.999);       // Z = the outward normal
  const Vec3 f = vf_force(s, p, Vec3::Zero());
  EXPECT_GT(f.dot(dir), 1.0);  // out of the sphere
  EXPECT_LT((f - f.dot(dir) * dir).norm(), 0.05 * f.norm());
}

TEST(VfFrames, CurveFollowingHoldsTheProbeOnTheCurve) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 0.1;
  o.cells_x = o.cells_y = 10;
  const geometry::MeshClosestPoint plane(
      geometry::make_height_field([](double, double) { return 0.0; }, o));
  geometry::Points curve(11, 3);
  for (int i = 0; i < 11; ++i) curve.row(i) << -0.04 + 0.008 * i, 0.0, 0.0;  // along x
  CurveFollowingOptions co;
  co.stiffness_N_m = 500.0;
  co.activation_distance_m = 0.005;
  const Vec3 p(0.01, 0.002, 0.0);  // 2 mm to the +y side
  const ImpedanceSpec s = curve_following(plane, curve, p, co);
  ASSERT_TRUE(s.enabled);
  EXPECT_TRUE(s.R_c.col(0).isApprox(Vec3::UnitX(), 1e-9));                     // X: tangent
  EXPECT_TRUE(s.R_c.col(2).isApprox(Vec3::UnitZ(), 1e-9));                     // Z: surface normal
  EXPECT_TRUE(s.R_c.col(1).isApprox(Vec3::UnitY(), 1e-9));                     // Y = Z × X
  EXPECT_TRUE(vf_force(s, p, Vec3::Zero()).isApprox(Vec3(0, -1.0, 0), 1e-9));  // back to the curve
  EXPECT_TRUE(vf_force(s, Vec3(0.01, -0.002, 0), Vec3::Zero()).isApprox(Vec3(0, 1.0, 0), 1e-9));
  EXPECT_NEAR(vf_force(s, Vec3(0.02, 0.0, 0.0), Vec3(0.05, 0, 0)).norm(), 0.0,
              1e-12);                                                               // free along
  EXPECT_FALSE(curve_following(plane, curve, Vec3(0.01, 0.006, 0.0), co).enabled);  // too far
  EXPECT_FALSE(curve_following(plane, curve.topRows(1), p, co).enabled);
}

}  // namespace
}  // namespace vfreg::robot
