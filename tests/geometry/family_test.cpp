// The phantom family: the specs vary what they claim and split into halves by seed, and each
// member's ground truth is what it says — the curve and the scan on the deformed surface, the
// coverage masks and curve routes as specified, normals present only where promised.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/family.hpp"

namespace vfreg::phantom {
namespace {

TEST(PhantomFamily, SpecsCoverEveryCategoryInBothHalves) {
  const std::vector<MemberSpec> specs = family_specs(24);
  ASSERT_EQ(specs.size(), 24u);
  for (const bool held : {false, true}) {
    std::set<int> patterns, routes, samplings;
    int n = 0;
    for (const MemberSpec& s : specs) {
      if (s.held_out != held) continue;
      ++n;
      patterns.insert(static_cast<int>(s.pattern));
      routes.insert(static_cast<int>(s.route));
      samplings.insert(static_cast<int>(s.sampling));
      EXPECT_GE(s.rotation_deg, 5.0);
      EXPECT_LE(s.rotation_deg, 30.0);
      EXPECT_GE(s.translation_mm, 5.0);
      EXPECT_LE(s.translation_mm, 20.0);
      EXPECT_GE(s.noise_mm, 0.1);
      EXPECT_LE(s.noise_mm, 0.5);
      EXPECT_LE(s.outlier_fraction, 0.15);
      EXPECT_LE(s.bend_mm, 8.0);
      for (const Push& p : s.pushes) EXPECT_TRUE(p.width_mm >= 10 && p.width_mm <= 25);
    }
    EXPECT_EQ(n, 12);
    EXPECT_EQ(patterns.size(), 2u);
    EXPECT_EQ(routes.size(), 3u);
    EXPECT_EQ(samplings.size(), 3u);
  }
  EXPECT_EQ(family_specs(24)[5].describe(), specs[5].describe());  // seeded
}

TEST(PhantomFamily, EachMembersTruthIsWhatItClaims) {
  int without_model_normals = 0, without_scan_normals = 0, rigid_only = 0;
  for (const MemberSpec& s : family_specs(24)) {
    SCOPED_TRACE(std::to_string(s.seed) + ": " + s.describe());
    const Member m = make_member(s);
    // The deformed surface: the model mesh through the true map, same faces.
    geometry::TriangleMesh deformed = m.model;
    deformed.vertices = m.deform(m.model.vertices);
    const geometry::MeshClosestPoint surface(deformed);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < m.curve_truth.rows(); i += 10)
      worst = std::max(worst, surface.closest(m.curve_truth.row(i).transpose()).distance);
    EXPECT_LT(worst, 0.1);  // the truth curve lies on the deformed tissue (a 1 mm mesh's sag)
    double sq = 0.0;
    for (Eigen::Index i = 0; i < m.scan_inliers; ++i)
      sq += std::pow(surface.closest(m.scan.points.row(i).transpose()).distance, 2);
    const double rms = std::sqrt(sq / m.scan_inliers);
    EXPECT_NEAR(rms, s.noise_mm, 0.25 * s.noise_mm + 0.03);  // the noise along the normal
    EXPECT_EQ(m.scan.points.rows() - m.scan_inliers,
              std::llround(s.outlier_fraction * m.scan_inliers));
    EXPECT_GE(m.coverage, 0.3);
    EXPECT_LE(m.coverage, 0.97);
    switch (s.route) {
      case CurveRoute::explored: EXPECT_EQ(m.curve_explored_share, 1.0); break;
      case CurveRoute::crosses_hole:
        EXPECT_LT(m.curve_explored_share, 1.0);
        // The hole sits on the curve's middle (t in 0.35–0.65): some sample there is unexplored.
        EXPECT_TRUE(std::any_of(m.curve_explored.begin() + m.curve_explored.size() / 3,
                                m.curve_explored.begin() + 2 * m.curve_explored.size() / 3,
                                [](char e) { return !e; }));
        break;
      case CurveRoute::runs_out:
        EXPECT_LT(m.curve_explored_share, 0.95);
        EXPECT_FALSE(m.curve_explored.back());  // its end is past the explored edge
        break;
    }
    EXPECT_EQ(m.model_points.has_normals(), s.model_normals);
    EXPECT_EQ(m.scan.has_normals(), s.scan_normals);
    without_model_normals += !s.model_normals;
    without_scan_normals += !s.scan_normals;
    rigid_only += s.bend_mm == 0.0 && s.pushes.empty() && s.twist_deg == 0.0;
    if (s.sampling == ModelSampling::vertices) {
      EXPECT_EQ(m.model_points.points, m.model.vertices);
    }
  }
  EXPECT_GT(without_model_normals, 0);
  EXPECT_GT(without_scan_normals, 0);
  EXPECT_GT(rigid_only, 0);
}

TEST(PhantomFamily, SameSpecSameMember) {
  const MemberSpec s = family_specs(4)[3];
  const Member a = make_member(s), b = make_member(s);
  EXPECT_EQ(a.scan.points, b.scan.points);
  EXPECT_EQ(a.curve_truth, b.curve_truth);
  EXPECT_THROW(family_specs(1), std::invalid_argument);
}

TEST(PhantomFamily, TheBendsCreaseLiesWhereTheSpecPutsIt) {
  MemberSpec s;  // the bend alone, no rigid motion
  s.pushes.clear(), s.twist_deg = 0.0, s.rotation_deg = 0.0, s.translation_mm = 0.0;
  s.bend_mm = 5.0, s.bend_axis_deg = 30.0, s.bend_centre_mm = 12.0;
  Member m;  // Member::deform reads only the spec
  m.spec = s;
  const Vec3 axis(std::cos(30.0 * M_PI / 180.0), std::sin(30.0 * M_PI / 180.0), 0.0);
  const double half = s.size_x_mm / 2;
  for (const double u : {-20.0, 0.0, 12.0, 12.0 + half}) {
    const Vec3 p = u * axis + Vec3(0.0, 0.0, 3.0) + 7.0 * Vec3(-axis.y(), axis.x(), 0.0);
    const Vec3 q = m.deform(p);
    EXPECT_NEAR((q - p).head<2>().norm(), 0.0, 1e-12);
    EXPECT_NEAR(q.z() - p.z(), -5.0 * (u - 12.0) * (u - 12.0) / (half * half), 1e-12) << u;
  }
  EXPECT_NEAR(m.deform(Vec3(12.0 * axis)).z(), 0.0, 1e-12);          // no droop at the crease
  EXPECT_NEAR(m.deform(Vec3((12.0 + half) * axis)).z(), -5.0, 1e-12);  // the full droop a half-length on
}

}  // namespace
}  // namespace vfreg::phantom
