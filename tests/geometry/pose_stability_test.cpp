// How well surface samples pin a rigid pose: known answers on a flat square (three directions
// held, three not at all), an ellipsoid that holds all six, a cylinder that lets the pose slide
// along its axis, and bad input.

#include "vfreg/geometry/pose_stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace vfreg::geometry {
namespace {

// A square grid on z = 0, centred, normals +z: mean u_x² = mean u_y² = 1/2 in the RMS frame.
void flat_square(Points& p, Points& n) {
  const int k = 21;
  p.resize(k * k, 3), n.resize(k * k, 3);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) p.row(i * k + j) << i - 10.0, j - 10.0, 0.0, n.row(i * k + j) << 0, 0, 1;
}

// k × k samples of a parametric surface: at(u, v) gives a point and its (unnormalized) normal.
template <class F>
void on_shape(Points& p, Points& n, F at) {
  const int k = 40;
  p.resize(k * k, 3), n.resize(k * k, 3);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      Vec3 q, m;
      at((i + 0.5) / k, (j + 0.5) / k, q, m);
      p.row(i * k + j) = q.transpose(), n.row(i * k + j) = m.normalized().transpose();
    }
}

TEST(PoseStability, AFlatSquareHoldsItsNormalTiltsAndNothingAlongIt) {
  Points p, n;
  flat_square(p, n);
  const double reg = 1e-3;
  const PoseStability s(p, n, reg);
  EXPECT_LT(s.centre().norm(), 1e-12);
  EXPECT_NEAR(s.radius(), std::sqrt(220.0 / 3.0), 1e-9);  // mean i² = 110/3 per axis
  // At the centre a pose error moves it by its translation: t_z held (information 1), t_x and
  // t_y not at all (information reg).
  EXPECT_NEAR(s.sensitivity(Vec3::Zero()), std::sqrt(1.0 / (1.0 + reg) + 2.0 / reg), 1e-9);
  // One radius along x, a turn about y (held: information 1/2) and about z (not) move it too.
  const Vec3 q = Vec3(s.radius(), 0.0, 0.0);
  EXPECT_NEAR(s.sensitivity(q), std::sqrt(1.0 / (1.0 + reg) + 2.0 / reg + 1.0 / (0.5 + reg) + 1.0 / reg), 1e-9);
  // Raised off the plane along its normal: turns about x and y now slide it too.
  EXPECT_GT(s.sensitivity(Vec3(0, 0, 3.0 * s.radius())), s.sensitivity(Vec3::Zero()));
}

TEST(PoseStability, AnEllipsoidHoldsEveryDirectionAndTheErrorGrowsWithTheLeverArm) {
  Points p, n;
  const double a = 30, b = 20, c = 12;
  on_shape(p, n, [&](double u, double v, Vec3& q, Vec3& m) {
    const double th = std::numbers::pi * u, ph = 2.0 * std::numbers::pi * v;
    q << a * std::sin(th) * std::cos(ph), b * std::sin(th) * std::sin(ph), c * std::cos(th);
    m << q.x() / (a * a), q.y() / (b * b), q.z() / (c * c);
  });
  const PoseStability s(p, n);
  Points fp, fn;
  flat_square(fp, fn);
  const PoseStability flat(fp, fn);
  const double at_centre = s.sensitivity(s.centre());
  EXPECT_LT(at_centre, 5.0);  // every translation held: information of order 1/3 each
  EXPECT_GT(flat.sensitivity(flat.centre()), 10.0 * at_centre);
  double last = at_centre;
  for (double d : {0.5, 1.0, 2.0, 4.0}) {  // along x, in radii
    const double here = s.sensitivity(s.centre() + Vec3(d * s.radius(), 0, 0));
    EXPECT_GT(here, last);
    last = here;
  }
}

TEST(PoseStability, ACylinderLetsThePoseSlideAlongItsAxis) {
  Points p, n;
  on_shape(p, n, [](double u, double v, Vec3& q, Vec3& m) {
    const double ph = 2.0 * std::numbers::pi * v;
    q << 10.0 * std::cos(ph), 10.0 * std::sin(ph), 40.0 * (u - 0.5);
    m << std::cos(ph), std::sin(ph), 0.0;
  });
  const double reg = 1e-3;
  const PoseStability s(p, n, reg);
  EXPECT_GT(s.sensitivity(s.centre()), std::sqrt(1.0 / reg));  // t_z is free
  // With a bump that catches the slide, the same samples hold it.
  Points pb = p, nb = n;
  pb.conservativeResize(p.rows() + 1, 3), nb.conservativeResize(n.rows() + 1, 3);
  pb.row(p.rows()) << 10.0, 0.0, 0.0, nb.row(n.rows()) << 0.0, 0.0, 1.0;
  EXPECT_LT(PoseStability(pb, nb, reg).sensitivity(s.centre()), s.sensitivity(s.centre()));
}

TEST(PoseStability, RefusesBadInput) {
  Points p, n;
  flat_square(p, n);
  EXPECT_THROW(PoseStability(Points(0, 3), Points(0, 3)), std::invalid_argument);
  EXPECT_THROW(PoseStability(p, n.topRows(3)), std::invalid_argument);
  EXPECT_THROW(PoseStability(p, n, 0.0), std::invalid_argument);
  EXPECT_THROW(PoseStability(p, n, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  Points bad = p;
  bad(5, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(PoseStability(bad, n), std::invalid_argument);
  // One point: a radius of 1, finite answers.
  EXPECT_TRUE(std::isfinite(PoseStability(p.topRows(1), n.topRows(1)).sensitivity(Vec3(1, 2, 3))));
}

}  // namespace
}  // namespace vfreg::geometry
