#include "vfreg/registration/kernel.hpp"

#include <cmath>

#include "for_each_range.hpp"
#include "vfreg/geometry/kdtree.hpp"

namespace vfreg::registration {
namespace {

constexpr Eigen::Index kRowGrain = 64;  // output rows per task (each row on its own)

}  // namespace

double Kernel::operator()(double r2) const {
  if (kind == KernelKind::gaussian) return std::exp(-r2 / (2.0 * width * width));
  const double q = std::sqrt(r2) / width;
  if (q >= 1.0) return 0.0;
  const double a = 1.0 - q;
  return a * a * a * a * (4.0 * q + 1.0);
}

Eigen::MatrixXd kernel_matrix(const Points& A, const Points& B, const Kernel& kernel,
                              Backend backend) {
  Eigen::MatrixXd G(A.rows(), B.rows());
  detail::for_each_range(backend, A.rows(), kRowGrain, [&](Eigen::Index i0, Eigen::Index i1) {
    for (Eigen::Index i = i0; i < i1; ++i) {
      for (Eigen::Index j = 0; j < B.rows(); ++j)
        G(i, j) = kernel((A.row(i) - B.row(j)).squaredNorm());
    }
  });
  return G;
}

Points kernel_apply(const Points& Z, const Points& C, const Eigen::MatrixXd& coefficients,
                    const Kernel& kernel, Backend backend) {
  Points out = Points::Zero(Z.rows(), 3);
  if (kernel.kind == KernelKind::wendland) {
    const geometry::KdTree tree(C);
    detail::for_each_range(backend, Z.rows(), kRowGrain, [&](Eigen::Index i0, Eigen::Index i1) {
      for (Eigen::Index i = i0; i < i1; ++i) {
        tree.for_each_within(Z.row(i).transpose(), kernel.width, [&](Eigen::Index j, double d2) {
          out.row(i) += kernel(d2) * coefficients.row(j);
        });
      }
    });
    return out;
  }
  detail::for_each_range(backend, Z.rows(), kRowGrain, [&](Eigen::Index i0, Eigen::Index i1) {
    for (Eigen::Index i = i0; i < i1; ++i) {
      Eigen::RowVector3d acc = Eigen::RowVector3d::Zero();
      for (Eigen::Index j = 0; j < C.rows(); ++j)
        acc += kernel((Z.row(i) - C.row(j)).squaredNorm()) * coefficients.row(j);
      out.row(i) = acc;
    }
  });
  return out;
}

}  // namespace vfreg::registration
