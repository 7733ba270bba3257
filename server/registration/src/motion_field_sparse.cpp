// Sparse solver: a compactly supported Wendland kernel keeps G sparse; CHOLMOD factors the scaled
// system with one symbolic analysis reused by every iteration's numeric factorization.

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <vector>

#include "motion_field.hpp"
#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

class SparseField final : public MotionField {
 public:
  SparseField(const Points& Y, const Kernel& kernel, Backend) : Y_(Y), kernel_(kernel) {
    const Eigen::Index M = Y.rows();
    const geometry::KdTree tree(Y);
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index j = 0; j < M; ++j) {
      tree.for_each_within(Y.row(j).transpose(), kernel.width, [&](Eigen::Index i, double d2) {
        if (i >= j) entries.emplace_back(i, j, kernel(d2));  // lower triangle, diagonal included
      });
    }
    G_.resize(M, M);
    G_.setFromTriplets(entries.begin(), entries.end());
    G_.makeCompressed();
    S_ = G_;
    cholmod_.analyzePattern(S_);
    W_ = Eigen::MatrixXd::Zero(M, 3);
    GW_ = Points::Zero(M, 3);
  }

  void solve(const EStepResult& e, const Points& Y, double sigma2, double lambda) override {
    // The scaled system of scaled_rhs, with G's sparsity pattern.
    const Eigen::VectorXd d = e.P1.cwiseSqrt();
    for (Eigen::Index col = 0; col < G_.outerSize(); ++col) {
      SpMat::InnerIterator g(G_, col);
      for (SpMat::InnerIterator s(S_, col); s; ++s, ++g) {
        s.valueRef() = d[g.row()] * g.value() * d[col] + (g.row() == col ? lambda * sigma2 : 0.0);
      }
    }
    cholmod_.factorize(S_);
    if (cholmod_.info() != Eigen::Success) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "nonrigid sparse solver: CHOLMOD factorization failed");
    }
    const Eigen::MatrixXd V = cholmod_.solve(scaled_rhs(e, Y, d));
    W_ = d.asDiagonal() * V;
    GW_ = G_.selfadjointView<Eigen::Lower>() * W_;
  }

  double penalty() const override { return (W_.array() * Eigen::MatrixXd(GW_).array()).sum(); }
  NonrigidStage stage(const geometry::Normalization& n) const override {
    return {n, Y_, W_, kernel_};
  }
  const char* name() const override { return "sparse"; }

 private:
  Points Y_;
  Kernel kernel_;
  SpMat G_, S_;
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> cholmod_;
  Eigen::MatrixXd W_;
};

}  // namespace

std::unique_ptr<MotionField> make_sparse(const Points& Y, const Kernel& kernel, Backend backend) {
  return std::make_unique<SparseField>(Y, kernel, backend);
}

}  // namespace vfreg::registration::detail
