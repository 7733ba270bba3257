// How well surface samples pin a rigid pose: known answers on a flat square (three directions
// held, three not at all), an ellipsoid that holds all six, a cylinder that lets the pose slide
// along its axis, the same built from running sums (PoseInformation), and bad input.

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

TEST(PoseStability, FromSumsEqualsFromSamplesAddedInAnyBatches) {
  Points p, n;
  on_shape(p, n, [](double u, double v, Vec3& q, Vec3& m) {
    const double th = std::numbers::pi * u, ph = 2.0 * std::numbers::pi * v;
    q << 30 * std::sin(th) * std::cos(ph), 20 * std::sin(th) * std::sin(ph), 12 * std::cos(th);
    m << q.x() / 900.0, q.y() / 400.0, q.z() / 144.0;
  });
  p.rowwise() += Eigen::RowVector3d(1000.0, -500.0, 250.0);  // far from the origin (mm)
  const PoseStability direct(p, n);
  PoseInformation info;
  info.add_all(p.topRows(7), n.topRows(7));
  for (Eigen::Index i = 7; i < p.rows(); ++i) info.add(p.row(i).transpose(), n.row(i).transpose());
  EXPECT_EQ(info.count(), p.rows());
  const PoseStability summed(info);
  EXPECT_NEAR((summed.centre() - direct.centre()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(summed.radius(), direct.radius(), 1e-9);
  for (const Vec3& q : {direct.centre(), Vec3(direct.centre() + Vec3(40, 0, 0)), Vec3(0, 0, 0)})
    EXPECT_NEAR(summed.sensitivity(q) / direct.sensitivity(q), 1.0, 1e-9);
  // A flat patch's free slides, pinned by a few tilted samples added to the sums.
  Points fp, fn;
  flat_square(fp, fn);
  PoseInformation flat;
  flat.add_all(fp, fn);
  const double before = PoseStability(flat).sensitivity(Vec3::Zero());
  EXPECT_NEAR(before, PoseStability(fp, fn).sensitivity(Vec3::Zero()), 1e-9 * before);
  for (int k = 0; k < 10; ++k) {
    flat.add(Vec3(k, 11, 0), Vec3(1, 0, 1).normalized());
    flat.add(Vec3(11, k, 0), Vec3(0, 1, 1).normalized());
  }
  EXPECT_LT(PoseStability(flat).sensitivity(Vec3::Zero()), 0.8 * before);
}

TEST(PoseStability, InAFixedFrameMoreOfTheSameFlatLeavesTheSlideAsFreeAsItWas) {
  Points fp, fn;
  flat_square(fp, fn);
  PoseInformation info;
  info.add_all(fp, fn);
  const PoseStability own(info);
  const PoseStability framed(info, own.frame());
  const Vec3 q(30, 5, 0);
  EXPECT_NEAR(framed.sensitivity(q), own.sensitivity(q), 1e-9 * own.sensitivity(q));
  // Flat samples far off: in their own frame the larger radius and count alone change the
  // answer; in the first frame the free slide and turn keep their information (reg), only the
  // tilts gain.
  for (int k = 0; k < 40; ++k) info.add(Vec3(40 + k % 5, 20 + k / 5, 0), Vec3::UnitZ());
  const double same = PoseStability(info, own.frame()).sensitivity(q);
  EXPECT_LE(same, own.sensitivity(q));
  EXPECT_GT(same, 0.999 * own.sensitivity(q));
  EXPECT_GT(std::abs(PoseStability(info).sensitivity(q) / own.sensitivity(q) - 1.0), 0.01);
  // Tilted ones pin the slide: information is only ever added in one frame.
  for (int k = 0; k < 10; ++k) info.add(Vec3(k, 11, 0), Vec3(1, 0, 1).normalized());
  EXPECT_LT(PoseStability(info, own.frame()).sensitivity(q), 0.8 * same);
  EXPECT_THROW(PoseStability(info, PoseFrame{Vec3::Zero(), 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(PoseStability(info, PoseFrame{Vec3::Zero(), 1.0, 0.0}), std::invalid_argument);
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
  EXPECT_THROW(PoseStability(PoseInformation{}), std::invalid_argument);
  PoseInformation info;
  EXPECT_THROW(info.add_all(p, n.topRows(3)), std::invalid_argument);
  EXPECT_THROW(info.add_all(bad, n), std::invalid_argument);
  EXPECT_EQ(info.count(), 0);
  // One point: a radius of 1, finite answers.
  EXPECT_TRUE(std::isfinite(PoseStability(p.topRows(1), n.topRows(1)).sensitivity(Vec3(1, 2, 3))));
}

}  // namespace
}  // namespace vfreg::geometry
