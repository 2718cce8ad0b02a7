// The per-cycle kernels of algorithms/src (small_kernels.h, product_kernels.h) at every
// compile-time size 1…6 and beyond: the unrolled folds (internal::ForEachAxis) perform the
// plain loops' operations in the same order, so their results are the same bits; GEMV is
// Eigen's `A * x` bit for bit; AllFinite() sees every non-finite entry wherever it is.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstring>
#include <limits>
#include <string>

#include "product_kernels.h"
#include "wls_test_problems.h"
#include "small_kernels.h"

namespace ftalloc::internal {
namespace {

using test::SameBits;

TEST(SmallKernels, AllFiniteFindsEveryNonFiniteEntryAtEveryPosition) {
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  for (int n = 0; n <= 9; ++n) {
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, -3.0, 5.0);
    if (n > 0) v[0] = std::numeric_limits<double>::max();  // huge, subnormal and −0 are finite
    if (n > 1) v[1] = std::numeric_limits<double>::denorm_min();
    if (n > 2) v[2] = -0.0;
    EXPECT_TRUE(AllFinite(v)) << n;
    for (int at = 0; at < n; ++at) {
      for (double special : specials) {
        Eigen::VectorXd bad = v;
        bad[at] = special;
        EXPECT_FALSE(AllFinite(bad)) << "n " << n << " at " << at << " value " << special;
      }
    }
  }
  Eigen::VectorXf f = Eigen::VectorXf::Constant(5, std::numeric_limits<float>::max());
  EXPECT_TRUE(AllFinite(f));
  f[4] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(AllFinite(f));
}

// The plain loops the kernels were written from (small_kernels.h before the folds).
void PlainSubtractProduct(const Eigen::MatrixXd& B, const Eigen::VectorXd& x, double* r) {
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (x[j] == 0.0) continue;
    for (Eigen::Index i = 0; i < B.rows(); ++i) r[i] -= B(i, j) * x[j];
  }
}
double PlainColumnDot(const Eigen::MatrixXd& B, Eigen::Index j, const double* v) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < B.rows(); ++i) sum += B(i, j) * v[i];
  return sum;
}
// (In double the solve multiplies by 1/l_ii rather than dividing by l_ii.)
void PlainCholeskySolve(const Eigen::MatrixXd& L, double* x) {
  const Eigen::Index k = L.rows();
  for (Eigen::Index i = 0; i < k; ++i) {
    double sum = x[i];
    for (Eigen::Index p = 0; p < i; ++p) sum -= L(i, p) * x[p];
    x[i] = sum * (1.0 / L(i, i));
  }
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    double sum = x[i];
    for (Eigen::Index p = i + 1; p < k; ++p) sum -= L(p, i) * x[p];
    x[i] = sum * (1.0 / L(i, i));
  }
}

// Float divides by l_ii (see CholeskySolveInPlace): the plain loops so.
TEST(SmallKernels, FloatCholeskySolveDividesAsThePlainLoopsDo) {
  test::Rng rng(32);
  using FloatMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxAxes, kMaxAxes>;
  for (int m = 1; m <= kMaxAxes; ++m) {
    const Eigen::MatrixXd root = test::RandomMatrix(rng, m, m);
    const FloatMatrix spd = (root * root.transpose() + Eigen::MatrixXd::Identity(m, m)).cast<float>();
    SmallCholesky<FloatMatrix> cholesky;
    ASSERT_EQ(cholesky.compute(spd).info(), Eigen::Success);
    const Eigen::VectorXf start = test::RandomVector(rng, m, -1, 1).cast<float>();
    Eigen::VectorXf solved = start, plain = start;
    CholeskySolveInPlace(cholesky, solved.data());
    const FloatMatrix& L = cholesky.matrixLLT();
    for (int i = 0; i < m; ++i) {
      float sum = plain[i];
      for (int p = 0; p < i; ++p) sum -= L(i, p) * plain[p];
      plain[i] = sum / L(i, i);
    }
    for (int i = m - 1; i >= 0; --i) {
      float sum = plain[i];
      for (int p = i + 1; p < m; ++p) sum -= L(p, i) * plain[p];
      plain[i] = sum / L(i, i);
    }
    EXPECT_TRUE(SameBits(solved, plain)) << "m " << m;
  }
}

TEST(SmallKernels, UnrolledKernelsGiveThePlainLoopsBitsAtEverySize) {
  test::Rng rng(31);
  for (int m = 1; m <= 8; ++m) {  // 7 and 8: the run-time fallback
    for (int trial = 0; trial < 20; ++trial) {
      const int n = test::UniformInt(rng, 1, 12);
      const Eigen::MatrixXd B = test::RandomMatrix(rng, m, n, -3, 3);
      Eigen::VectorXd x = test::RandomVector(rng, n, -2, 2);
      if (n > 2) x[1] = 0.0;  // a skipped column
      const Eigen::VectorXd start = test::RandomVector(rng, m, -1, 1);
      const std::string where = "m " + std::to_string(m) + " n " + std::to_string(n);

      Eigen::VectorXd fast = start, plain = start;
      SubtractProduct(B, x, fast.data());
      PlainSubtractProduct(B, x, plain.data());
      EXPECT_TRUE(SameBits(fast, plain)) << where;

      Eigen::VectorXd selected = start, selected_plain = start;
      SubtractProductOf(B, [&](Eigen::Index j) { return j % 2 == 0 ? x[j] : 0.0; }, selected.data());
      Eigen::VectorXd even = x;
      for (int j = 1; j < n; j += 2) even[j] = 0.0;
      PlainSubtractProduct(B, even, selected_plain.data());
      EXPECT_TRUE(SameBits(selected, selected_plain)) << where;

      for (int j = 0; j < n; ++j) {
        const double a = ColumnDot(B, j, start.data()), b = PlainColumnDot(B, j, start.data());
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << where << " column " << j;
      }

      // The factor of a positive definite m×m matrix, of kMaxAxes capacity as the active sets
      // keep it (m ≤ 6), else a plain one; and what it solves, against the plain loops.
      const Eigen::MatrixXd root = test::RandomMatrix(rng, m, m);
      const Eigen::MatrixXd spd = root * root.transpose() + Eigen::MatrixXd::Identity(m, m);
      Eigen::VectorXd solved = start, solved_plain = start;
      Eigen::MatrixXd L;
      if (m <= kMaxAxes) {
        SmallCholesky<AxisMatrix> cholesky;
        ASSERT_EQ(cholesky.compute(spd).info(), Eigen::Success);
        CholeskySolveInPlace(cholesky, solved.data());
        L = cholesky.matrixLLT().triangularView<Eigen::Lower>();
      } else {
        SmallCholesky<Eigen::MatrixXd> cholesky;
        ASSERT_EQ(cholesky.compute(spd).info(), Eigen::Success);
        CholeskySolveInPlace(cholesky, solved.data());
        L = cholesky.matrixLLT().triangularView<Eigen::Lower>();
      }
      PlainCholeskySolve(L, solved_plain.data());
      EXPECT_TRUE(SameBits(solved, solved_plain)) << where;
      // and it solves: ‖spd·x − start‖ at rounding
      EXPECT_LE((spd * solved - start).lpNorm<Eigen::Infinity>(), 1e-12 * spd.norm() * solved.norm() + 1e-14) << where;

      Eigen::VectorXd product(m), eigen_product(m);
      Gemv(B, x, product);
      eigen_product.noalias() = B * x;
      EXPECT_TRUE(SameBits(product, eigen_product)) << where;
      // A zero x (u_p = 0, a command at rest): +0 rows, as Eigen's, from the register-held sums.
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      product.setConstant(7.0);  // not read: Gemv assigns
      Gemv(B, zero, product, /*finite_matrix=*/true);
      eigen_product.noalias() = B * zero;
      EXPECT_TRUE(SameBits(product, eigen_product)) << where << " (x = 0)";
      double rows[kMaxAxes + 2];
      RowDots(B, x.data(), rows);
      for (int i = 0; i < m; ++i) {
        const double expected = B.row(i).dot(x);
        EXPECT_EQ(std::memcmp(&rows[i], &expected, sizeof expected), 0) << where << " row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::internal
