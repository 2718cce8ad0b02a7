// Matrix–vector products of the per-cycle path with the exact arithmetic of the Eigen 3.4
// expressions they replace (no result changes by a bit), without GEMV's ~100 instructions of
// dispatch per call at m ≤ 6. Internal to ftalloc::algorithms. Reproduced: `res += alpha*A*x`
// (A column-major m×n) is per row c = 0; c += A(i,j)·x_j, j = 0…n−1 (blocks of 16 from n ≥ 128,
// each its own c); res_i = c·alpha + res_i. `res = A*x`: res = 0, alpha = 1. A runtime 1×n A:
// res += alpha·(dot product from its first term). No fused multiply-add (no -mfma).
#pragma once

#include <Eigen/Core>

#include "static_size.h"

namespace ftalloc::internal {

// FTALLOC_SMALL_KERNELS: the general loops only, for flash (the same results; static_size.h).
#if FTALLOC_SMALL_KERNELS
inline constexpr bool kSmallKernels = true;
#else
inline constexpr bool kSmallKernels = false;
#endif

namespace product_detail {

// A with M ≤ kMaxAxes rows (B: m×n): columns outer, one accumulator per row in registers. The
// per-row order of the sum is Eigen's; only the loop nest differs.
template <int M>
void AccumulateShort(const double* A, Eigen::Index cols, const double* x, double alpha, double* res) {
  const Eigen::Index block_cols = cols < 128 ? cols : 16;  // m ≤ 6: Eigen's stride test picks 16
  for (Eigen::Index j2 = 0; j2 < cols; j2 += block_cols) {
    const Eigen::Index jend = j2 + block_cols < cols ? j2 + block_cols : cols;
    ForEachAxis(std::integral_constant<int, M>{}, [&](auto... i) {  // unrolled over the rows
      double c[M] = {};
      for (Eigen::Index j = j2; j < jend; ++j) {
        const double* column = A + j * M;
        const double xj = x[j];
        ((c[i] += column[i] * xj), ...);
      }
      ((res[i] = c[i] * alpha + res[i]), ...);
    });
  }
}

// res = A x with M ≤ kMaxAxes rows and fewer than 128 columns (one block): Eigen's res = 0, then
// res_i = c_i·1 + res_i, is c_i + 0 — formed in registers and stored once. Zeroing res in memory
// first (a memset) and loading it back as packets stalled store-to-load forwarding at odd m:
// τ_achieved's product had cost 30 ns of a 240 ns WLS cycle at m = 5.
template <int M>
void AssignShort(const double* A, Eigen::Index cols, const double* x, double* res) {
  ForEachAxis(std::integral_constant<int, M>{}, [&](auto... i) {  // unrolled over the rows
    double c[M] = {};
    for (Eigen::Index j = 0; j < cols; ++j) {
      const double* column = A + j * M;
      const double xj = x[j];
      ((c[i] += column[i] * xj), ...);
    }
    ((res[i] = c[i] + 0.0), ...);
  });
}

// A with N ≤ kMaxAxes columns (B⁺: n×m, fewer than 128): rows outer, the N-term sum unrolled.
template <int N>
void AccumulateNarrow(const double* A, Eigen::Index rows, const double* x, double alpha, double* res) {
  for (Eigen::Index i = 0; i < rows; ++i) {
    double c = 0.0;
    ForEachAxis(std::integral_constant<int, N>{}, [&](auto... j) { ((c += A[j * rows + i] * x[j]), ...); });
    res[i] = c * alpha + res[i];
  }
}

// Any shape, the same arithmetic.
inline void AccumulateGeneral(const double* A, Eigen::Index rows, Eigen::Index cols, const double* x, double alpha,
                              double* res) {
  const Eigen::Index block_cols = cols < 128 ? cols : 16;
  for (Eigen::Index j2 = 0; j2 < cols; j2 += block_cols) {
    const Eigen::Index jend = j2 + block_cols < cols ? j2 + block_cols : cols;
    for (Eigen::Index i = 0; i < rows; ++i) {
      double c = 0.0;
      const double* a = A + j2 * rows + i;
      for (Eigen::Index j = j2; j < jend; ++j, a += rows) c += *a * x[j];
      res[i] = c * alpha + res[i];
    }
  }
}

}  // namespace product_detail

// res ← res + alpha·A x for A column-major rows×cols with leading dimension `rows`.
// finite_matrix: A is known finite (a validated B), which makes a zero x a shortcut.
inline void GemvAccumulate(const double* A, Eigen::Index rows, Eigen::Index cols, const double* x, double alpha,
                           double* res, bool finite_matrix = false) {
  using namespace product_detail;
  if (rows == 1) {  // Eigen's inner-product fallback
    double dot = A[0] * x[0];
    for (Eigen::Index j = 1; j < cols; ++j) dot += A[j] * x[j];
    res[0] += alpha * dot;
    return;
  }
  // x = 0 (u_p = 0, the usual preferred command) and A finite: every row's sum is +0 (+0 plus
  // ±0 products), so res_i = (+0)·alpha + res_i is all that is left of the product. (With an
  // infinite entry the product would be NaN: not taken then.)
  bool zero = finite_matrix;
  for (Eigen::Index j = 0; j < cols && zero; ++j) zero = x[j] == 0.0;
  if (zero) {
    for (Eigen::Index i = 0; i < rows; ++i) res[i] = 0.0 * alpha + res[i];
    return;
  }
  if (kSmallKernels) return AccumulateGeneral(A, rows, cols, x, alpha, res);
  switch (rows) {  // B (m×n, m ≤ 6)
    case 2: return AccumulateShort<2>(A, cols, x, alpha, res);
    case 3: return AccumulateShort<3>(A, cols, x, alpha, res);
    case 4: return AccumulateShort<4>(A, cols, x, alpha, res);
    case 5: return AccumulateShort<5>(A, cols, x, alpha, res);
    case 6: return AccumulateShort<6>(A, cols, x, alpha, res);
    default: break;
  }
  switch (cols) {  // B⁺ (n×m, m ≤ 6)
    case 1: return AccumulateNarrow<1>(A, rows, x, alpha, res);
    case 2: return AccumulateNarrow<2>(A, rows, x, alpha, res);
    case 3: return AccumulateNarrow<3>(A, rows, x, alpha, res);
    case 4: return AccumulateNarrow<4>(A, rows, x, alpha, res);
    case 5: return AccumulateNarrow<5>(A, rows, x, alpha, res);
    case 6: return AccumulateNarrow<6>(A, rows, x, alpha, res);
    default: return AccumulateGeneral(A, rows, cols, x, alpha, res);
  }
}

// res ← A x (`res.noalias() = A * x`). B's shapes (2…6 rows, fewer than 128 columns) take
// AssignShort, whose +0 start gives a zero x the same +0 rows as the shortcut below.
inline void Gemv(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& res, bool finite_matrix = false) {
  using namespace product_detail;
  if (!kSmallKernels && A.cols() < 128) {
    switch (A.rows()) {
      case 2: return AssignShort<2>(A.data(), A.cols(), x.data(), res.data());
      case 3: return AssignShort<3>(A.data(), A.cols(), x.data(), res.data());
      case 4: return AssignShort<4>(A.data(), A.cols(), x.data(), res.data());
      case 5: return AssignShort<5>(A.data(), A.cols(), x.data(), res.data());
      case 6: return AssignShort<6>(A.data(), A.cols(), x.data(), res.data());
      default: break;
    }
  }
  for (Eigen::Index i = 0; i < A.rows(); ++i) res[i] = 0.0;
  GemvAccumulate(A.data(), A.rows(), A.cols(), x.data(), 1.0, res.data(), finite_matrix);
}

// (A x)_i = A(i,0)x_0 + A(i,1)x_1 + … summed from the first term: `A.row(i).dot(x)` (a strided
// row is not vectorised, so Eigen's reduction is this sequential sum).
inline double RowDot(const Eigen::MatrixXd& A, Eigen::Index i, const double* x) {
  const Eigen::Index rows = A.rows(), cols = A.cols();
  const double* a = A.data() + i;
  double sum = a[0] * x[0];
  for (Eigen::Index j = 1; j < cols; ++j) sum += a[j * rows] * x[j];
  return sum;
}

namespace product_detail {
template <int M>
void RowDotsShort(const double* A, Eigen::Index cols, const double* x, double* out) {
  ForEachAxis(std::integral_constant<int, M>{}, [&](auto... i) {  // unrolled over the rows
    double c[M] = {(A[i] * x[0])...};
    for (Eigen::Index j = 1; j < cols; ++j) {
      const double* column = A + j * M;
      const double xj = x[j];
      ((c[i] += column[i] * xj), ...);
    }
    ((out[i] = c[i]), ...);
  });
}
}  // namespace product_detail

// out_i = RowDot(A, i, x) for every row of A (at most kMaxAxes rows; out has room for them).
inline void RowDots(const Eigen::MatrixXd& A, const double* x, double* out) {
  using namespace product_detail;
  switch (kSmallKernels ? 0 : A.rows()) {
    case 1: return RowDotsShort<1>(A.data(), A.cols(), x, out);
    case 2: return RowDotsShort<2>(A.data(), A.cols(), x, out);
    case 3: return RowDotsShort<3>(A.data(), A.cols(), x, out);
    case 4: return RowDotsShort<4>(A.data(), A.cols(), x, out);
    case 5: return RowDotsShort<5>(A.data(), A.cols(), x, out);
    case 6: return RowDotsShort<6>(A.data(), A.cols(), x, out);
    default:
      for (Eigen::Index i = 0; i < A.rows(); ++i) out[i] = RowDot(A, i, x);
  }
}

}  // namespace ftalloc::internal
