// The phantom family: the specs vary what they claim and split into halves by seed, and each
// member's ground truth is what it says — the curve and the scan on the deformed surface, the
// coverage masks and curve routes as specified, normals present only where promised — for both
// kinds of member; the second kind's fold, presses and stretch move the tissue as specified.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/family.hpp"

namespace vfreg::phantom {
namespace {

constexpr FamilyKind kKinds[] = {FamilyKind::dome, FamilyKind::lobes};

TEST(PhantomFamily, SpecsCoverEveryCategoryInBothHalves) {
  for (const FamilyKind kind : kKinds) {
  SCOPED_TRACE(to_string(kind));
  const std::vector<MemberSpec> specs = family_specs(24, 1, kind);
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
      EXPECT_EQ(s.kind, kind);
      EXPECT_LE(s.bend_mm, 8.0);
      for (const Push& p : s.pushes) EXPECT_TRUE(p.width_mm >= 10 && p.width_mm <= 25);
      if (kind == FamilyKind::lobes) {
        EXPECT_TRUE(s.bend_mm == 0.0 && s.pushes.empty() && s.twist_deg == 0.0);
        EXPECT_TRUE(s.lobes.lobes.size() >= 2 && s.lobes.lobes.size() <= 4);
        EXPECT_LE(std::abs(s.lobes.fold_deg), 12.0);
        EXPECT_LE(s.lobes.stretch, 0.015);
        for (const Press& p : s.lobes.presses) EXPECT_TRUE(p.radius_mm >= 12 && p.radius_mm <= 35);
      }
    }
    EXPECT_EQ(n, 12);
    EXPECT_EQ(patterns.size(), 2u);
    EXPECT_EQ(routes.size(), 3u);
    EXPECT_EQ(samplings.size(), 3u);
  }
  EXPECT_EQ(family_specs(24, 1, kind)[5].describe(), specs[5].describe());  // seeded
  }
}

TEST(PhantomFamily, BothKindsShareAllButTheTissue) {
  const std::vector<MemberSpec> dome = family_specs(24), lobes = family_specs(24, 1, FamilyKind::lobes);
  int moved = 0;
  for (std::size_t i = 0; i < dome.size(); ++i) {
    const MemberSpec &a = dome[i], &b = lobes[i];
    EXPECT_EQ(a.held_out, b.held_out);
    EXPECT_EQ(a.pattern, b.pattern);
    EXPECT_EQ(a.route, b.route);
    EXPECT_EQ(a.patches.size(), b.patches.size());
    EXPECT_EQ(a.box_x0, b.box_x0);
    EXPECT_EQ(a.rotation_deg, b.rotation_deg);
    EXPECT_EQ(a.noise_mm, b.noise_mm);
    EXPECT_EQ(a.deformed(), b.deformed()) << a.seed;  // the same members stay undeformed
    moved += b.deformed();
  }
  EXPECT_GE(moved, 16);
  const Member a = make_member(dome[2]), b = make_member(lobes[2]);
  EXPECT_EQ(a.scan_inliers, b.scan_inliers);  // the same exploration of another tissue
  EXPECT_GT((a.curve_truth - b.curve_truth).rowwise().norm().maxCoeff(), 1.0);
}

class PhantomFamilyKind : public ::testing::TestWithParam<FamilyKind> {};

TEST_P(PhantomFamilyKind, EachMembersTruthIsWhatItClaims) {
  int without_model_normals = 0, without_scan_normals = 0, rigid_only = 0;
  for (const MemberSpec& s : family_specs(24, 1, GetParam())) {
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
    rigid_only += !s.deformed();
    if (!s.deformed()) {  // the true map is the rigid motion alone
      const Vec3 p(3.0, -4.0, m.height(3.0, -4.0)), q(-20.0, 9.0, m.height(-20.0, 9.0));
      EXPECT_NEAR((m.deform(p) - m.deform(q)).norm(), (p - q).norm(), 1e-9);
    }
    if (s.sampling == ModelSampling::vertices) {
      EXPECT_EQ(m.model_points.points, m.model.vertices);
    }
  }
  EXPECT_GT(without_model_normals, 0);
  EXPECT_GT(without_scan_normals, 0);
  EXPECT_GT(rigid_only, 0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, PhantomFamilyKind, ::testing::ValuesIn(kKinds),
                         [](const auto& info) { return std::string(to_string(info.param)); });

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

// A member of the second kind with one part of its deformation and no rigid motion.
Member lobes_member(const LobesSpec& l) {
  Member m;  // Member::deform and height read only the spec
  m.spec.kind = FamilyKind::lobes;
  m.spec.rotation_deg = 0.0, m.spec.translation_mm = 0.0;
  m.spec.lobes = l;
  m.spec.lobes.lobes = {{5.0, -3.0, 15.0, 10.0, 30.0, 8.0}};
  m.spec.lobes.curl_per_mm = 0.01, m.spec.lobes.curl_axis_deg = 20.0;
  return m;
}

TEST(PhantomFamily, TheFoldTurnsOneSideAboutItsHinge) {
  LobesSpec l;
  l.fold_deg = 10.0, l.fold_axis_deg = 60.0, l.fold_offset_mm = 4.0, l.fold_width_mm = 2.0;
  const Member m = lobes_member(l);
  const Vec3 a(std::cos(M_PI / 3), std::sin(M_PI / 3), 0.0), along(-a.y(), a.x(), 0.0);
  const Vec3 hinge = 4.0 * a + Vec3(0, 0, m.height(4.0 * a.x(), 4.0 * a.y()));  // on the hinge line
  const double t = 10.0 * M_PI / 180.0;
  for (const double u : {30.0, 45.0}) {  // far on the folded side: turned down by the whole angle
    for (const double z : {0.0, 6.0}) {
      const Vec3 p = hinge + u * a + 7.0 * along + Vec3(0, 0, z), q = m.deform(p);
      const Vec3 expect = hinge + (u * std::cos(t) + z * std::sin(t)) * a + 7.0 * along +
                          Vec3(0, 0, -u * std::sin(t) + z * std::cos(t));
      EXPECT_NEAR((q - expect).norm(), 0.0, 1e-9) << u << " " << z;
    }
  }
  const Vec3 still = hinge - 30.0 * a + Vec3(0, 0, 5.0);  // the other side stays
  EXPECT_NEAR((m.deform(still) - still).norm(), 0.0, 1e-9);
  const Vec3 on_line = hinge + 9.0 * along;  // the hinge line stays
  EXPECT_NEAR((m.deform(on_line) - on_line).norm(), 0.0, 1e-12);
}

TEST(PhantomFamily, APressesAlongTheSurfaceNormalWithItsDrag) {
  LobesSpec l;
  l.presses = {{-6.0, 2.0, 20.0, 3.0, 0.5, -0.8}};
  const Member m = lobes_member(l);
  const auto on = [&](double x, double y) -> Vec3 { return Vec3(x, y, m.height(x, y)); };
  const auto moved = [&](double x, double y, double share) -> Vec3 {  // `share` of the press at (x, y)
    const double h = 1e-5;
    const Vec3 up = Vec3((m.height(x - h, y) - m.height(x + h, y)) / (2 * h),
                         (m.height(x, y - h) - m.height(x, y + h)) / (2 * h), 1.0).normalized();
    return on(x, y) + share * (Vec3(0.5, -0.8, 0.0) - 3.0 * up);
  };
  EXPECT_NEAR((m.deform(on(-6.0, 2.0)) - moved(-6.0, 2.0, 1.0)).norm(), 0.0, 1e-6);
  // Half-way out, the Wendland profile's (1 − ½)⁴(1 + 2) = 3/16 of it; none past the support.
  EXPECT_NEAR((m.deform(on(4.0, 2.0)) - moved(4.0, 2.0, 3.0 / 16.0)).norm(), 0.0, 1e-6);
  EXPECT_EQ(m.deform(on(14.5, 2.0)), on(14.5, 2.0));
}

TEST(PhantomFamily, TheStretchIsInPlaneAlongItsAxis) {
  LobesSpec l;
  l.stretch = 0.01, l.stretch_axis_deg = 90.0;
  const Member m = lobes_member(l);
  const Vec3 p(12.0, -30.0, 4.0);
  EXPECT_NEAR((m.deform(p) - (p + Vec3(0.0, -0.3, 0.0))).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace vfreg::phantom
