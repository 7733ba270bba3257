// Low-rank solver: G ≈ QΛQᵀ from a Nyström sample, and the Woodbury identity (Myronenko & Song
// 2010, section 5): W = (1/λσ²)·[F − dPQ·(λσ²Λ⁻¹ + Qᵀ·dPQ)⁻¹·(QᵀF)], F = PX − d(P1)·Y, dPQ =
// d(P1)·Q.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <random>

#include "motion_field.hpp"
#include "tall_products.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::registration::detail {
namespace {

// Greedy farthest-point landmarks: an even cover of Y, so the Nyström factor sees all of it.
std::vector<Eigen::Index> farthest_points(const Points& Y, Eigen::Index L, unsigned seed) {
  const Eigen::Index M = Y.rows();
  std::vector<Eigen::Index> chosen;
  chosen.reserve(static_cast<size_t>(L));
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(M, std::numeric_limits<double>::infinity());
  Eigen::Index next = static_cast<Eigen::Index>(std::mt19937(seed)() % static_cast<unsigned>(M));
  for (Eigen::Index k = 0; k < L; ++k) {
    chosen.push_back(next);
    const Eigen::RowVector3d p = Y.row(next);
    d2 = d2.cwiseMin((Y.rowwise() - p).rowwise().squaredNorm());
    d2.maxCoeff(&next);
  }
  return chosen;
}

class LowRankField final : public MotionField {
 public:
  LowRankField(const Points& Y, const Kernel& kernel, const NonrigidOptions& o)
      : kernel_(kernel), backend_(o.backend) {
    const Eigen::Index M = Y.rows();
    const int cap = o.rank > 0 ? o.rank : o.max_rank;
    const Eigen::Index L = std::min<Eigen::Index>(M, std::max<Eigen::Index>(2 * cap, 64));
    const auto idx = farthest_points(Y, L, o.seed);
    landmarks_.resize(L, 3);
    for (Eigen::Index k = 0; k < L; ++k) landmarks_.row(k) = Y.row(idx[static_cast<size_t>(k)]);
    const Eigen::MatrixXd C = kernel_matrix(Y, landmarks_, kernel, o.backend);            // M × L
    const Eigen::MatrixXd WL = kernel_matrix(landmarks_, landmarks_, kernel, o.backend);  // L × L
    // G ≈ C·WL⁺·Cᵀ = B·Bᵀ with B = C·U·Σ^-½; the eigenpairs of B·Bᵀ come from BᵀB = Ṽ·S·Ṽᵀ.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_w(WL);
    const Eigen::VectorXd sw = eig_w.eigenvalues();
    Eigen::Index keep = 0;
    while (keep < L && sw[L - 1 - keep] > 1e-12 * sw[L - 1]) ++keep;
    const Eigen::MatrixXd U = eig_w.eigenvectors().rightCols(keep) *
                              sw.tail(keep).cwiseSqrt().cwiseInverse().asDiagonal();  // L × keep
    const Eigen::MatrixXd B = tall_times(C, U, backend_);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_b(tall_gram(B, {}, backend_));
    const Eigen::VectorXd s = eig_b.eigenvalues().reverse();
    Eigen::Index K = 0;
    if (o.rank > 0) {
      K = o.rank;
      if (K > keep) {
        throw RegistrationError(RegistrationError::Kind::invalid_input,
                                "nonrigid lowrank: rank " + std::to_string(K) +
                                    " exceeds the numerical rank " + std::to_string(keep) +
                                    " of the kernel matrix");
      }
    } else {
      while (K < std::min<Eigen::Index>(keep, cap) && s[K] > o.eigen_tolerance * s[0]) ++K;
    }
    K = std::max<Eigen::Index>(K, 1);
    lambda_ = s.head(K);
    const Eigen::MatrixXd Vk = eig_b.eigenvectors().rowwise().reverse().leftCols(K);
    MK_ = U * Vk * lambda_.cwiseSqrt().cwiseInverse().asDiagonal();  // L × K
    Q_ = tall_times(C, MK_, backend_);                               // M × K, orthonormal
    Z_ = Eigen::MatrixXd::Zero(K, 3);
    GW_ = Points::Zero(M, 3);
  }

  void solve(const EStepResult& e, const Points& Y, double sigma2, double lambda) override {
    const double ls = lambda * sigma2;
    const Eigen::MatrixXd F = Eigen::MatrixXd(e.PX) - e.P1.asDiagonal() * Eigen::MatrixXd(Y);
    Eigen::MatrixXd inner = tall_gram(Q_, e.P1, backend_);  // Qᵀ·dPQ, without dPQ itself
    inner.diagonal() += ls * lambda_.cwiseInverse();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(inner);
    if (ldlt.info() != Eigen::Success) {
      throw RegistrationError(RegistrationError::Kind::numerical,
                              "nonrigid lowrank solver: the Woodbury system is singular");
    }
    const Eigen::MatrixXd y = ldlt.solve(tall_transpose_times(Q_, F, backend_));
    const Eigen::MatrixXd W = (F - e.P1.asDiagonal() * tall_times(Q_, y, backend_)) / ls;
    Z_ = tall_transpose_times(Q_, W, backend_);
    GW_ = tall_times(Q_, lambda_.asDiagonal() * Z_, backend_);
  }

  double penalty() const override { return (Z_.transpose() * lambda_.asDiagonal() * Z_).trace(); }
  NonrigidStage stage(const geometry::Normalization& n) const override {
    return {n, landmarks_, MK_ * (lambda_.asDiagonal() * Z_), kernel_};
  }
  const char* name() const override { return "lowrank"; }
  int rank() const override { return static_cast<int>(lambda_.size()); }

 private:
  Kernel kernel_;
  Backend backend_;
  Points landmarks_;
  Eigen::MatrixXd MK_;      // L × K: Q = G(Y, landmarks)·MK
  Eigen::MatrixXd Q_;       // M × K
  Eigen::VectorXd lambda_;  // K eigenvalues, largest first
  Eigen::MatrixXd Z_;       // QᵀW, K × 3
};

}  // namespace

std::unique_ptr<MotionField> make_lowrank(const Points& Y, const Kernel& kernel,
                                          const NonrigidOptions& options) {
  return std::make_unique<LowRankField>(Y, kernel, options);
}

}  // namespace vfreg::registration::detail
