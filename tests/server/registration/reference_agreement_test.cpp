// The engine against the plain reference CPD (stored P, generic solves) on small sets: every
// algorithm and solver agrees to 1e-9 after the same number of EM iterations.

#include <gtest/gtest.h>

#include "reference_cpd.hpp"
#include "test_sets.hpp"
#include "vfreg/registration/cpd.hpp"

namespace vfreg::registration {
namespace {

using namespace testsets;

constexpr int kIterations = 25;

template <class O>
O fixed_run(O o) {
  o.max_iterations = kIterations;
  o.tolerance = 0.0;
  o.truncation = 0.0;
  o.accelerate = false;  // the reference is plain EM
  return o;
}

double rel(const Points& a, const Eigen::MatrixXd& b) {
  return (Eigen::MatrixXd(a) - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

struct Sets {
  Points X, Y;
};
Sets small_sets() {
  const Points Y = blob(60, 3);
  geometry::Similarity T{geometry::rotation_about({0.3, 1, 0.2}, 0.35), {4, -3, 2}, 1.0};
  return {with_outliers(with_noise(deform(T.apply(blob(70, 4))), 0.3, 5), 6, 6), Y};
}

TEST(ReferenceAgreement, Rigid) {
  const Sets s = small_sets();
  for (bool scale : {false, true}) {
    RigidOptions o;
    o.scale = scale;
    const auto r = register_rigid(s.X, s.Y, fixed_run(o));
    EXPECT_EQ(r.stats.iterations, kIterations);
    EXPECT_LT(rel(r.moved, reference::rigid(s.X, s.Y, 0.1, kIterations, scale)), 1e-9)
        << "scale " << scale;
  }
}

TEST(ReferenceAgreement, Affine) {
  const Sets s = small_sets();
  const auto r = register_affine(s.X, s.Y, fixed_run(AffineOptions{}));
  EXPECT_LT(rel(r.moved, reference::affine(s.X, s.Y, 0.1, kIterations)), 1e-9);
}

TEST(ReferenceAgreement, NonrigidDenseAndSerial) {
  const Sets s = small_sets();
  const auto ref = reference::nonrigid(s.X, s.Y, 0.1, 2.0, kIterations,
                                       [](double r2) { return std::exp(-r2 / (2 * 0.8 * 0.8)); });
  for (Backend backend : {Backend::serial, Backend::tbb}) {
    NonrigidOptions o;
    o.beta = 0.8;
    o.solver = NonrigidSolver::dense;
    o.backend = backend;
    const auto r = register_nonrigid(s.X, s.Y, fixed_run(o));
    EXPECT_EQ(r.stats.solver, "dense");
    EXPECT_LT(rel(r.moved, ref), 1e-9);
  }
}

TEST(ReferenceAgreement, NonrigidSparseWendland) {
  const Sets s = small_sets();
  const double h = 1.2;
  const auto ref = reference::nonrigid(s.X, s.Y, 0.1, 2.0, kIterations, [h](double r2) {
    const double q = std::sqrt(r2) / h;
    return q >= 1 ? 0.0 : std::pow(1 - q, 4) * (4 * q + 1);
  });
  NonrigidOptions o;
  o.solver = NonrigidSolver::sparse;
  o.wendland_support = h;
  const auto r = register_nonrigid(s.X, s.Y, fixed_run(o));
  EXPECT_EQ(r.stats.solver, "sparse");
  EXPECT_LT(rel(r.moved, ref), 1e-9);
}

TEST(ReferenceAgreement, NonrigidLowRankWithinItsTruncation) {
  // With every point a landmark and eigenvalues kept down to 1e-12 of the largest, the low-rank
  // field is the dense one but for the dropped spectrum.
  const Sets s = small_sets();
  const auto ref = reference::nonrigid(s.X, s.Y, 0.1, 2.0, kIterations,
                                       [](double r2) { return std::exp(-r2 / (2 * 0.8 * 0.8)); });
  NonrigidOptions o;
  o.beta = 0.8;
  o.solver = NonrigidSolver::lowrank;
  o.eigen_tolerance = 1e-12;
  const auto r = register_nonrigid(s.X, s.Y, fixed_run(o));
  EXPECT_EQ(r.stats.solver, "lowrank");
  EXPECT_GT(r.stats.rank, 10);
  EXPECT_LT(rel(r.moved, ref), 1e-6);
  // A coarse rank is further off.
  o.eigen_tolerance = 1e-3;
  const auto coarse = register_nonrigid(s.X, s.Y, fixed_run(o));
  EXPECT_LT(coarse.stats.rank, r.stats.rank);
  EXPECT_LT(rel(coarse.moved, ref), 0.1);
  EXPECT_GT(rel(coarse.moved, ref), rel(r.moved, ref));
}

}  // namespace
}  // namespace vfreg::registration
