// FixtureGeometry::check: what a fixture version must be before the robot renders it.

#include <gtest/gtest.h>

#include <limits>

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/model/fixture_geometry.hpp"

namespace vfreg::robot {
namespace {

struct Version {
  geometry::TriangleMesh mesh;
  geometry::Points curve;
  Eigen::VectorXd error;
};

Version good() {  // a 60 × 60 mm patch and a 40 mm curve on it, mm
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 60.0;
  o.cells_x = o.cells_y = 6;
  Version v;
  v.mesh = geometry::make_height_field([](double, double) { return 0.0; }, o);
  v.curve.resize(3, 3);
  v.curve << -20, 0, 0, 0, 0, 0, 20, 0, 0;
  v.error = Eigen::Vector3d(0.2, 0.3, 0.4);
  return v;
}

std::string check(const Version& v) {
  return FixtureGeometry::check(v.mesh, v.curve, v.error);
}

TEST(FixtureCheck, AGoodVersionPasses) {
  EXPECT_EQ(check(good()), "");
  Version v = good();
  v.error.resize(0);  // no confidence is fine
  EXPECT_EQ(check(v), "");
  v.curve.row(2) << 40, 0, 8;  // past the patch's edge by 10 mm: within the margin (15 mm)
  EXPECT_EQ(check(v), "");
}

TEST(FixtureCheck, EachDefectIsRefusedWithItsReason) {
  struct Case {
    const char* what;
    void (*spoil)(Version&);
  };
  const Case cases[] = {
      {"1 samples", [](Version& v) { v.curve = v.curve.topRows(1).eval(); v.error.resize(0); }},
      {"0 samples", [](Version& v) { v.curve.resize(0, 3); v.error.resize(0); }},
      {"no faces", [](Version& v) { v.mesh.faces.resize(0, 3); }},
      {"NaN or Inf", [](Version& v) { v.curve(1, 2) = std::numeric_limits<double>::infinity(); }},
      {"not finite", [](Version& v) { v.mesh.vertices(3, 0) = std::numeric_limits<double>::quiet_NaN(); }},
      {"indexes past", [](Version& v) { v.mesh.faces(0, 1) = static_cast<int>(v.mesh.vertices.rows()); }},
      {"2 values for 3", [](Version& v) { v.error = Eigen::Vector2d(0.1, 0.1); }},
      {"negative or not finite", [](Version& v) { v.error[1] = -0.5; }},
      {"outside the tissue", [](Version& v) { v.curve.col(1).array() += 200.0; }},
  };
  for (const Case& c : cases) {
    Version v = good();
    c.spoil(v);
    const std::string why = check(v);
    EXPECT_NE(why.find(c.what), std::string::npos) << c.what << ": '" << why << "'";
    EXPECT_THROW(FixtureGeometry::build(1, v.mesh, v.curve, v.error, Placement{}),
                 std::invalid_argument)
        << c.what;
  }
}

}  // namespace
}  // namespace vfreg::robot
