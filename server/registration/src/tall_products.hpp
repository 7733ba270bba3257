#pragma once
// Internal: products with a tall factor (M rows, M the model's points) for the low-rank solver,
// cut into row blocks that TBB's threads take in parallel. The blocks depend on M alone and their
// partial sums add in block order, so both backends give the same bits on any machine.

#include <Eigen/Core>

#include "vfreg/registration/options.hpp"

namespace vfreg::registration::detail {

// A·B for A of M rows (each block of rows computed on its own: no sums across blocks).
Eigen::MatrixXd tall_times(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Backend backend);

// Aᵀ·diag(d)·A (d ≥ 0; empty d: all 1), symmetric, for A of M rows.
Eigen::MatrixXd tall_gram(const Eigen::MatrixXd& A, const Eigen::VectorXd& d, Backend backend);

// Aᵀ·B for A and B of M rows each.
Eigen::MatrixXd tall_transpose_times(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     Backend backend);

}  // namespace vfreg::registration::detail
