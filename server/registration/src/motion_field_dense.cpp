// Dense solver: G stored, the symmetric scaled system solved by Cholesky each iteration.

#include <Eigen/Cholesky>

#include "motion_field.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration::detail {
namespace {

class DenseField final : public MotionField {
 public:
  DenseField(const Points& Y, const Kernel& kernel, Backend backend)
      : Y_(Y),
        kernel_(kernel),
        G_(kernel_matrix(Y, Y, kernel, backend)),
        W_(Eigen::MatrixXd::Zero(Y.rows(), 3)) {
    GW_ = Points::Zero(Y.rows(), 3);
  }

  void solve(const EStepResult& e, const Points& Y, double sigma2, double lambda) override {
    const Eigen::VectorXd d = e.P1.cwiseSqrt();
    Eigen::MatrixXd S = d.asDiagonal() * G_ * d.asDiagonal();
    S.diagonal().array() += lambda * sigma2;
    const Eigen::MatrixXd rhs = scaled_rhs(e, Y, d);
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "nonrigid dense solver: the system is not positive definite");
    }
    W_ = d.asDiagonal() * llt.solve(rhs);
    GW_ = G_ * W_;
  }

  double penalty() const override { return (W_.array() * Eigen::MatrixXd(GW_).array()).sum(); }
  NonrigidStage stage(const geometry::Normalization& n) const override {
    return {n, Y_, W_, kernel_};
  }
  const char* name() const override { return "dense"; }

 private:
  Points Y_;
  Kernel kernel_;
  Eigen::MatrixXd G_;
  Eigen::MatrixXd W_;
};

}  // namespace

Eigen::MatrixXd scaled_rhs(const EStepResult& e, const Points& Y, const Eigen::VectorXd& d) {
  Eigen::MatrixXd rhs(Y.rows(), 3);
  for (Eigen::Index m = 0; m < Y.rows(); ++m) {
    rhs.row(m) =
        (d[m] > 0.0 ? Eigen::RowVector3d(e.PX.row(m) / d[m]) : Eigen::RowVector3d::Zero()) -
        d[m] * Y.row(m);
  }
  return rhs;
}

std::unique_ptr<MotionField> make_dense(const Points& Y, const Kernel& kernel, Backend backend) {
  return std::make_unique<DenseField>(Y, kernel, backend);
}

}  // namespace vfreg::registration::detail
