#include "tall_products.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "for_each_range.hpp"

namespace vfreg::registration::detail {
namespace {

using Index = Eigen::Index;

constexpr Index kMinRows = 256;  // a block's rows at least: below that a product is not worth a task
constexpr Index kMaxBlocks = 16;  // the partial sums kept at once at most

// Row ranges [first, end) of a tall factor's M rows: a function of M alone.
struct Blocks {
  Index M = 0, rows = 0, count = 0;
  explicit Blocks(Index m) : M(m) {
    count = std::clamp<Index>(M / kMinRows, 1, kMaxBlocks);
    rows = (M + count - 1) / count;
    count = M == 0 ? 0 : (M + rows - 1) / rows;
  }
  Index first(Index b) const { return b * rows; }
  Index size(Index b) const { return std::min(rows, M - first(b)); }
};

// body(block) for each block, one task each.
template <class Body>
void for_each_block(Backend backend, Index count, Body&& body) {
  for_each_range(backend, count, 1, [&](Index b0, Index b1) {
    for (Index b = b0; b < b1; ++b) body(b);
  });
}

// Σ_blocks part(block's rows), the parts added in block order.
template <class Part>
Eigen::MatrixXd sum_of_blocks(Index M, Index rows_out, Index cols_out, Backend backend, Part&& part) {
  const Blocks blocks(M);
  std::vector<Eigen::MatrixXd> parts(static_cast<std::size_t>(blocks.count));
  for_each_block(backend, blocks.count, [&](Index b) {
    parts[static_cast<std::size_t>(b)] = part(blocks.first(b), blocks.size(b));
  });
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows_out, cols_out);
  for (const Eigen::MatrixXd& p : parts) sum += p;
  return sum;
}

void require(bool ok, const char* who, Index a, Index b) {
  if (!ok)
    throw std::invalid_argument(std::string(who) + ": sizes " + std::to_string(a) + " and " +
                                std::to_string(b) + " do not match");
}

}  // namespace

Eigen::MatrixXd tall_times(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Backend backend) {
  require(A.cols() == B.rows(), "tall_times", A.cols(), B.rows());
  Eigen::MatrixXd out(A.rows(), B.cols());
  const Blocks blocks(A.rows());
  for_each_block(backend, blocks.count, [&](Index b) {
    const Index first = blocks.first(b), n = blocks.size(b);
    out.middleRows(first, n).noalias() = A.middleRows(first, n) * B;
  });
  return out;
}

Eigen::MatrixXd tall_gram(const Eigen::MatrixXd& A, const Eigen::VectorXd& d, Backend backend) {
  require(d.size() == 0 || d.size() == A.rows(), "tall_gram", A.rows(), d.size());
  const Eigen::MatrixXd lower = sum_of_blocks(A.rows(), A.cols(), A.cols(), backend, [&](Index first, Index n) {
    Eigen::MatrixXd part = Eigen::MatrixXd::Zero(A.cols(), A.cols());
    if (d.size() == 0) {
      part.selfadjointView<Eigen::Lower>().rankUpdate(A.middleRows(first, n).transpose());
    } else {  // Aᵀ·diag(d)·A = (diag(√d)·A)ᵀ·(diag(√d)·A): one triangle's work
      const Eigen::MatrixXd scaled = d.segment(first, n).cwiseSqrt().asDiagonal() * A.middleRows(first, n);
      part.selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    }
    return part;
  });
  return Eigen::MatrixXd(lower.selfadjointView<Eigen::Lower>());
}

Eigen::MatrixXd tall_transpose_times(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     Backend backend) {
  require(A.rows() == B.rows(), "tall_transpose_times", A.rows(), B.rows());
  return sum_of_blocks(A.rows(), A.cols(), B.cols(), backend, [&](Index first, Index n) {
    return Eigen::MatrixXd(A.middleRows(first, n).transpose() * B.middleRows(first, n));
  });
}

}  // namespace vfreg::registration::detail
