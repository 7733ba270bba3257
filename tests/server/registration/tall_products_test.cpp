// The low-rank solver's blocked products against Eigen's plain ones, across the block boundaries,
// the same bits from both backends, and bad sizes.
#include "tall_products.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace vfreg::registration::detail {
namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
  return A;
}

double max_rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return 1e300;
  if (b.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

class TallProducts : public ::testing::TestWithParam<Eigen::Index> {};

TEST_P(TallProducts, MatchThePlainProducts) {
  const Eigen::Index M = GetParam();
  const Eigen::MatrixXd A = random_matrix(M, 37, 1), B = random_matrix(37, 5, 2),
                        C = random_matrix(M, 3, 3);
  const Eigen::VectorXd d = random_matrix(M, 1, 4).cwiseAbs();
  for (Backend backend : {Backend::serial, Backend::tbb}) {
    EXPECT_LT(max_rel(tall_times(A, B, backend), A * B), 1e-13) << M;
    EXPECT_LT(max_rel(tall_gram(A, d, backend), A.transpose() * d.asDiagonal() * A), 1e-13) << M;
    EXPECT_LT(max_rel(tall_gram(A, {}, backend), A.transpose() * A), 1e-13) << M;
    EXPECT_LT(max_rel(tall_transpose_times(A, C, backend), A.transpose() * C), 1e-13) << M;
  }
}

// One row, a block's least (256) either side, many blocks with a short last one, more rows than
// 16 blocks of the least: every way the rows are cut.
INSTANTIATE_TEST_SUITE_P(Rows, TallProducts, ::testing::Values(1, 255, 256, 257, 1000, 4099, 9000));

TEST(TallProducts, BothBackendsGiveTheSameBits) {
  const Eigen::MatrixXd A = random_matrix(5003, 40, 5), C = random_matrix(5003, 3, 6);
  const Eigen::VectorXd d = random_matrix(5003, 1, 7).cwiseAbs();
  EXPECT_EQ(tall_gram(A, d, Backend::serial), tall_gram(A, d, Backend::tbb));
  EXPECT_EQ(tall_transpose_times(A, C, Backend::serial), tall_transpose_times(A, C, Backend::tbb));
  EXPECT_EQ(tall_times(A, A.transpose() * C, Backend::serial),
            tall_times(A, A.transpose() * C, Backend::tbb));
  const Eigen::MatrixXd G = tall_gram(A, d, Backend::tbb);
  EXPECT_EQ(G, G.transpose());  // both triangles the same numbers
}

TEST(TallProducts, NoRowsGiveEmptyAndZeroResults) {
  const Eigen::MatrixXd A(0, 4), C(0, 3);
  EXPECT_EQ(tall_times(A, Eigen::MatrixXd::Ones(4, 2), Backend::tbb).rows(), 0);
  EXPECT_EQ(tall_gram(A, Eigen::VectorXd(0), Backend::tbb), Eigen::MatrixXd::Zero(4, 4));
  EXPECT_EQ(tall_transpose_times(A, C, Backend::tbb), Eigen::MatrixXd::Zero(4, 3));
}

TEST(TallProducts, MismatchedSizesAreRefused) {
  const Eigen::MatrixXd A = random_matrix(300, 4, 8);
  EXPECT_THROW(tall_times(A, Eigen::MatrixXd::Ones(5, 2), Backend::tbb), std::invalid_argument);
  EXPECT_THROW(tall_gram(A, Eigen::VectorXd::Ones(299), Backend::tbb), std::invalid_argument);
  EXPECT_THROW(tall_transpose_times(A, Eigen::MatrixXd::Ones(301, 3), Backend::serial),
               std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::registration::detail
