#include "vfreg/geometry/primitives.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace vfreg::geometry {
namespace {

TEST(Primitives, BoxHasOutwardFacesAndExactArea) {
  const TriangleMesh box = make_box({2.0, 3.0, 4.0});
  EXPECT_EQ(box.vertex_count(), 8);
  EXPECT_EQ(box.face_count(), 12);
  EXPECT_NEAR(surface_area(box), 2 * (2 * 3 + 3 * 4 + 2 * 4), 1e-12);
  for (Eigen::Index f = 0; f < box.face_count(); ++f) {
    const Vec3 c = (box.corner(f, 0) + box.corner(f, 1) + box.corner(f, 2)) / 3.0;
    EXPECT_GT(box.face_normals.row(f).dot(c), 0.0) << "face " << f << " points inward";
    EXPECT_NEAR(box.face_normals.row(f).norm(), 1.0, 1e-15);
  }
}

TEST(Primitives, IcosphereVerticesLieOnTheSphere) {
  const double r = 7.5;
  const TriangleMesh s = make_icosphere(r, 4);
  EXPECT_EQ(s.face_count(), 20 * 256);
  EXPECT_EQ(s.vertex_count(), 10 * 256 + 2);
  for (Eigen::Index i = 0; i < s.vertex_count(); ++i) {
    EXPECT_NEAR(s.vertices.row(i).norm(), r, 1e-12);
    EXPECT_GT(s.vertex_normals.row(i).dot(s.vertices.row(i)), 0.99 * r);
  }
  EXPECT_NEAR(surface_area(s), 4 * std::numbers::pi * r * r, 0.005 * 4 * std::numbers::pi * r * r);
}

TEST(Primitives, HeightFieldFollowsTheFunction) {
  const TriangleMesh m = make_height_field([](double x, double y) { return 0.1 * x - 0.2 * y + 3; },
                                           {.size_x = 10, .size_y = 8, .cells_x = 5, .cells_y = 4});
  EXPECT_EQ(m.vertex_count(), 6 * 5);
  EXPECT_EQ(m.face_count(), 2 * 5 * 4);
  const Vec3 n = Vec3(-0.1, 0.2, 1.0).normalized();
  for (Eigen::Index f = 0; f < m.face_count(); ++f)
    EXPECT_NEAR(m.face_normals.row(f).dot(n), 1.0, 1e-12);
  for (Eigen::Index i = 0; i < m.vertex_count(); ++i) {
    EXPECT_NEAR(m.vertices(i, 2), 0.1 * m.vertices(i, 0) - 0.2 * m.vertices(i, 1) + 3, 1e-12);
  }
}

TEST(Primitives, ValidationNamesTheBadFace) {
  TriangleMesh m = make_box({1, 1, 1});
  m.faces(5, 1) = 99;
  try {
    require_valid(m, "test mesh");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("face 5 refers to vertex 99 of 8"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make_icosphere(-1, 2), std::invalid_argument);
  EXPECT_THROW(require_valid(TriangleMesh{}, "empty"), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
