#pragma once
// The motion-field kernels of nonrigid CPD: the Gaussian of Myronenko & Song (eq. 19) and a
// compactly supported, positive-definite Wendland kernel for the sparse solver.

#include <Eigen/Core>

#include "vfreg/geometry/types.hpp"
#include "vfreg/registration/options.hpp"

namespace vfreg::registration {

using geometry::Points;

enum class KernelKind {
  gaussian,  // exp(−r² / 2β²)
  wendland,  // (1 − r/h)⁴₊ (4r/h + 1): Wendland φ₃,₁, positive definite in R³, zero beyond h
};

struct Kernel {
  KernelKind kind = KernelKind::gaussian;
  double width = 1.0;  // β for the Gaussian, the support radius h for Wendland

  double operator()(double r2) const;
};

// G(A, B): |A| × |B|, parallel over rows (backend).
Eigen::MatrixXd kernel_matrix(const Points& A, const Points& B, const Kernel& kernel,
                              Backend backend = Backend::tbb);

// G(Z, C)·coefficients without storing G: |Z| × 3. The Wendland sum visits only centres within h.
Points kernel_apply(const Points& Z, const Points& centers, const Eigen::MatrixXd& coefficients,
                    const Kernel& kernel, Backend backend = Backend::tbb);

}  // namespace vfreg::registration
