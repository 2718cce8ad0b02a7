// SmallCholesky and AddSymmetricRankOne against Eigen::LLT and selfadjointView().rankUpdate(),
// which they replace in the active sets: the same bits (not merely close), the same failure on
// a matrix that is not positive definite, in double and in float, at every size the active
// sets factor (1…kMaxAxes) and on conditions up to the ones the Schur path refines (1e12).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstring>
#include <random>

#include "scalar_types.h"
#include "small_cholesky.h"

namespace ftalloc {
namespace {

template <typename Scalar>
using AxisMatrixOf = typename ScalarTypes<Scalar>::AxisMatrix;

template <typename Scalar>
bool SameBits(const AxisMatrixOf<Scalar>& a, const AxisMatrixOf<Scalar>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(Scalar) * static_cast<std::size_t>(a.size())) == 0;
}

// S = c·I + Σ_j d_j b_j b_jᵀ (lower triangle), the way the WLS Schur path builds it: by
// AddSymmetricRankOne and by Eigen, from n random columns of spread 10^±spread and weights.
template <typename Scalar>
void Assemble(std::mt19937& rng, int size, int columns, double spread, AxisMatrixOf<Scalar>* ours,
              AxisMatrixOf<Scalar>* eigen) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0), exponent(-spread, spread);
  const Scalar floor = static_cast<Scalar>(std::pow(10.0, exponent(rng) - spread));
  ours->setZero(size, size);
  ours->diagonal().setConstant(floor);
  *eigen = *ours;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> column(size);
  for (int j = 0; j < columns; ++j) {
    for (int i = 0; i < size; ++i) column[i] = static_cast<Scalar>(entry(rng) * std::pow(10.0, exponent(rng)));
    const Scalar weight = static_cast<Scalar>(std::pow(10.0, exponent(rng)));
    AddSymmetricRankOne(*ours, column.data(), weight);
    eigen->template selfadjointView<Eigen::Lower>().rankUpdate(column, weight);
  }
}

template <typename Scalar>
void ExpectEigensFactor(int seed) {
  std::mt19937 rng(seed);
  int compared = 0, failed = 0;
  for (int size = 1; size <= kMaxAxes; ++size) {
    for (double spread : {0.0, 1.0, 3.0, 6.0}) {
      for (int trial = 0; trial < 40; ++trial) {
        AxisMatrixOf<Scalar> ours, eigen;
        const int columns = 1 + trial % (2 * size + 3);  // fewer columns than rows: S near singular
        Assemble<Scalar>(rng, size, columns, spread, &ours, &eigen);
        ASSERT_TRUE(SameBits<Scalar>(ours, eigen)) << "rank-one updates differ, size " << size;
        SmallCholesky<AxisMatrixOf<Scalar>> small;
        Eigen::LLT<AxisMatrixOf<Scalar>> llt;
        small.compute(ours);
        llt.compute(eigen);
        ASSERT_EQ(small.info(), llt.info()) << "size " << size << ", spread " << spread << ", trial " << trial;
        if (llt.info() != Eigen::Success) {
          ++failed;
          continue;
        }
        ASSERT_TRUE(SameBits<Scalar>(small.matrixLLT(), llt.matrixLLT()))
            << "size " << size << ", spread " << spread << ", trial " << trial << "\nours\n"
            << small.matrixLLT() << "\nEigen\n" << llt.matrixLLT();
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);  // the comparison ran on factors, not only on failures
  (void)failed;
}

TEST(SmallCholesky, FactorsBitForBitAsEigenLltInDouble) { ExpectEigensFactor<double>(20261214); }
TEST(SmallCholesky, FactorsBitForBitAsEigenLltInFloat) { ExpectEigensFactor<float>(20261215); }

TEST(SmallCholesky, FailsWhereEigenFailsOnMatricesThatAreNotPositiveDefinite) {
  AxisMatrix indefinite(3, 3);
  indefinite << 4, 0, 0,  //
      2, 1, 0,            // l_11² = 1 − 1 = 0: the second pivot is zero
      1, 3, 5;
  SmallCholesky<AxisMatrix> small;
  Eigen::LLT<AxisMatrix> llt;
  EXPECT_EQ(small.compute(indefinite).info(), Eigen::NumericalIssue);
  EXPECT_EQ(llt.compute(indefinite).info(), Eigen::NumericalIssue);
  indefinite(0, 0) = -1;
  EXPECT_EQ(small.compute(indefinite).info(), Eigen::NumericalIssue);
  AxisMatrix definite(2, 2);
  definite << 4, 0, 2, 5;  // lower triangle (4, 2; 2, 5): L = (2, 0; 1, 2)
  ASSERT_EQ(small.compute(definite).info(), Eigen::Success);
  EXPECT_EQ(small.matrixLLT()(0, 0), 2.0);
  EXPECT_EQ(small.matrixLLT()(1, 0), 1.0);
  EXPECT_EQ(small.matrixLLT()(1, 1), 2.0);
}

}  // namespace
}  // namespace ftalloc
