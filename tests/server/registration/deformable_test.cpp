// DReg on the phantom: better than textbook nonrigid CPD, a VF curve error below the rigid
// stage's, and the usual contract.

#include "vfreg/registration/deformable.hpp"

#include <gtest/gtest.h>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/phantom.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration {
namespace {

struct Fixture {
  phantom::Phantom ph = phantom::make_phantom();
  geometry::PointSet Pa = geometry::sample_surface(ph.model, {.spacing = 1.5, .seed = 3});
  Points truth = ph.deform(Pa.points);
  geometry::KdTree explored{Points(ph.exploration.points.topRows(ph.exploration_inliers))};

  double region_rms(const Transform& T) const {
    const Points moved = T.apply(Pa.points);
    double s = 0;
    int n = 0;
    for (Eigen::Index m = 0; m < truth.rows(); ++m) {
      if (explored.nearest(truth.row(m).transpose()).distance2 >= 4.0) continue;
      s += (moved.row(m) - truth.row(m)).squaredNorm(), ++n;
    }
    return std::sqrt(s / n);
  }
  double curve_error(const Transform& T) const {  // ε_o, eq. 5, on the explored part of the curve
    const Points c = T.apply(ph.curve_model);
    double e = 0;
    int n = 0;
    for (Eigen::Index i = 0; i < c.rows(); i += 10) {
      if (explored.nearest(ph.curve_deformed.row(i).transpose()).distance2 > 4.0) continue;
      e += std::pow(
          geometry::closest_point_on_polyline(ph.curve_deformed, c.row(i).transpose()).distance, 2),
          ++n;
    }
    return std::sqrt(e / n);
  }
};

TEST(Deformable, DoesNotSlideOnThePhantom) {
  const Fixture f;
  const auto dreg = register_deformable(f.ph.exploration, f.Pa, {});
  const auto textbook = register_nonrigid(f.ph.exploration.points, f.Pa.points, {});
  const auto rigid = register_rigid(f.ph.exploration.points, f.Pa.points, {});
  EXPECT_EQ(dreg.transform.kind(), "rigid+nonrigid+rigid");
  EXPECT_LT(f.region_rms(dreg.transform), 1.0);  // measured 0.55 mm (perf/RESULTS.md)
  EXPECT_LT(f.region_rms(dreg.transform), f.region_rms(rigid.transform));
  EXPECT_LT(f.region_rms(dreg.transform), 0.4 * f.region_rms(textbook.transform));
  EXPECT_LT(f.curve_error(dreg.transform), f.curve_error(rigid.transform));
  EXPECT_LT((dreg.transform.apply(f.Pa.points) - dreg.moved).cwiseAbs().maxCoeff(), 1e-9);
}

// The second, weighted rigid pass started from the first pass's pose: two rigid stages chained,
// the transform still reproducing `moved`, and the result near the landed one on the phantom.
TEST(Deformable, WeightedRigidPassFromTheFirstPoseChainsItsStages) {
  const Fixture f;
  DeformableOptions o;
  o.weighted_rigid_from_first = true;
  const auto chained = register_deformable(f.ph.exploration, f.Pa, o);
  const auto landed = register_deformable(f.ph.exploration, f.Pa, {});
  EXPECT_EQ(chained.transform.kind(), "rigid+rigid+nonrigid+rigid");
  EXPECT_LT((chained.transform.apply(f.Pa.points) - chained.moved).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(f.region_rms(chained.transform), f.region_rms(landed.transform) + 0.2);
}

// A bare point-set model (a .txt without normals): DReg estimates the normals its point-to-plane
// pulls need, and comes out near the run with the mesh's normals — not at isotropic CPD's error.
TEST(Deformable, EstimatesTheNormalsABareModelLacks) {
  const Fixture f;
  const geometry::PointSet bare{f.Pa.points, {}};
  const auto with = register_deformable(f.ph.exploration, f.Pa, {});
  const auto without = register_deformable(f.ph.exploration, bare, {});
  DeformableOptions iso;
  iso.tangential_weight = 1.0;
  const auto isotropic = register_deformable(f.ph.exploration, bare, iso);
  const double w = f.region_rms(with.transform), b = f.region_rms(without.transform),
               i = f.region_rms(isotropic.transform);
  EXPECT_LT(b, 1.15 * w + 0.05) << "with the mesh's normals " << w;
  EXPECT_LT(b, i) << "isotropic " << i;
}

TEST(Deformable, ProgressNumbersBothStagesAndCancels) {
  const Fixture f;
  int last = 0;
  DeformableOptions o;
  o.progress = [&](const IterationInfo& i) {
    EXPECT_GT(i.iteration,
              last);  // on across stages (a refused SQUAREM step is counted, not shown)
    last = i.iteration;
    return i.iteration < 40;
  };
  const auto r = register_deformable(f.ph.exploration, f.Pa, o);
  EXPECT_EQ(r.stats.termination, Termination::cancelled);
  EXPECT_GE(last, 40);
  EXPECT_LE(last, 41);
  EXPECT_EQ(r.stats.iterations, last);
}

// Scan lines 5 mm apart over a surface with a 3 mm bump pushed up: a narrow isotropic field drags
// the model sideways onto the lines; point-to-plane pulls (tangential weight 0) bend it and leave
// it in place.
TEST(Deformable, PointToPlanePullsDoNotDragTheSurfaceOntoScanLines) {
  geometry::PointSet Y;
  const int n = 41;
  Y.points.resize(n * n, 3);
  Y.normals.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -20.0 + i, y = -20.0 + j;
      Y.points.row(i * n + j) << x, y, 0.02 * x * y;  // a gentle saddle: no sliding symmetry
      Y.normals.row(i * n + j) = Eigen::RowVector3d(-0.02 * y, -0.02 * x, 1.0).normalized();
    }
  geometry::PointSet X;
  std::vector<Eigen::RowVector3d> rows;
  for (double x = -20.0; x <= 20.0; x += 5.0)
    for (double y = -20.0; y <= 20.0; y += 0.5)
      rows.emplace_back(x, y, 0.02 * x * y + 3.0 * std::exp(-(x * x + y * y) / 128.0));
  X.points.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i)
    X.points.row(static_cast<Eigen::Index>(i)) = rows[i];
  auto sideways = [&](double tangential_weight) {
    DeformableOptions o;
    o.beta_mm = 6.0;
    o.regularization_sigma_mm = 0.3;
    o.lambda = 1.0;
    o.tangential_weight = tangential_weight;
    o.coverage_sigmas = 0.0;
    const auto r = register_deformable(X, Y, o);
    // The sideways motion a rigid shift does not explain: x displacement minus its mean.
    const Eigen::VectorXd dx = r.moved.col(0) - Y.points.col(0);
    return std::sqrt((dx.array() - dx.mean()).square().mean());
  };
  const double isotropic = sideways(1.0), planes = sideways(0.0);
  std::printf("sideways x motion (RMS about its mean): isotropic %.3f mm, point-to-plane %.3f mm\n",
              isotropic, planes);
  EXPECT_GT(isotropic, 0.3);           // pulled toward the nearest line
  EXPECT_LT(planes, 0.4 * isotropic);  // stays put in the plane
  // Normals of any length work as their direction; zero normals fall back to isotropic pulls.
  {
    geometry::PointSet scaled = Y, none = Y;
    scaled.normals *= 3.0;
    none.normals.setZero();
    DeformableOptions o;
    o.beta_mm = 6.0;
    o.backend = Backend::serial;  // one summation order: the runs differ by rounding alone
    const auto a = register_deformable(X, Y, o), b = register_deformable(X, scaled, o);
    EXPECT_LT((a.moved - b.moved).cwiseAbs().maxCoeff(), 1e-6);  // mm
    o.tangential_weight = 1.0;
    const auto iso = register_deformable(X, Y, o);
    o.tangential_weight = 0.0;
    const auto zero = register_deformable(X, none, o);
    EXPECT_LT((zero.moved - iso.moved).cwiseAbs().maxCoeff(), 1e-9);
  }
  NonrigidOptions bad;
  bad.tangential_weight = 1.5;
  EXPECT_THROW(register_nonrigid(X.points, Y.points, bad), RegistrationError);
  bad.tangential_weight = 0.0;
  bad.moving_normals = Y.normals.topRows(5);
  EXPECT_THROW(register_nonrigid(X.points, Y.points, bad), RegistrationError);
}

TEST(Deformable, RejectsBadOptions) {
  const Fixture f;
  DeformableOptions o;
  o.beta_mm = 0;
  EXPECT_THROW(register_deformable(f.ph.exploration, f.Pa, o), RegistrationError);
  EXPECT_THROW(register_deformable(geometry::PointSet{}, f.Pa, {}), RegistrationError);
}

}  // namespace
}  // namespace vfreg::registration
