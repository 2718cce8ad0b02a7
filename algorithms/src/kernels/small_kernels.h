// Loops for the small dense sizes of allocation (m ≤ 6 axes, n of order 10), written out:
// Eigen's general kernels (GEMV, triangular solves) are tuned for large sizes and spend more
// on dispatch than on arithmetic here. Internal to ftalloc::algorithms.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "ftalloc/problem.h"
#include "small_cholesky.h"
#include "static_size.h"

namespace ftalloc::internal {

// True when a and b have the same shape and the same bytes. For values that passed
// validation (finite) this is equality, except that −0 and +0 differ: a cache keyed on it only
// misses then, never hits wrongly.
template <typename A, typename B>
bool SameBytes(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename A::Scalar) * static_cast<std::size_t>(a.size())) == 0;
}

// Whether every entry of v is finite. x·0 is ±0 for a finite x and NaN for ±∞ or NaN, so the
// sum of the x·0 is 0 exactly when every x is finite: a multiply and an add per entry, in two
// independent sums (a packed pair), where std::isfinite costs a compare and flag logic each
// (Eigen's allFinite() forms v − v and reduces it, several times more at these sizes).
template <typename Vector>
inline bool AllFinite(const Vector& v) {
  using Scalar = typename Vector::Scalar;
  const Eigen::Index n = v.size();
  Scalar even = Scalar(0), odd = Scalar(0);
  Eigen::Index i = 0;
  for (; i + 1 < n; i += 2) {
    even += v[i] * Scalar(0);
    odd += v[i + 1] * Scalar(0);
  }
  if (i < n) even += v[i] * Scalar(0);
  return even + odd == Scalar(0);
}

// r ← r − Σ_j b_j·x_j over the columns of B in order, x_j = coefficient(j) (columns with x_j = 0
// skipped), r not part of B. In the scalar of B. At a compile-time m, r is held in registers
// across the columns (a store and a load of r per column would chain the columns through memory).
template <typename Scalar, typename Coefficient>
[[gnu::always_inline]] inline void SubtractProductOf(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B,
                                                     Coefficient coefficient, Scalar* __restrict r) {
  WithStaticSize(B.rows(), [&](auto m) {
    const Eigen::Index n = B.cols();
    if constexpr (std::is_integral_v<decltype(m)>) {  // a run-time m (beyond kMaxAxes)
      for (Eigen::Index j = 0; j < n; ++j) {
        const Scalar xj = coefficient(j);
        if (xj == Scalar(0)) continue;
        const Scalar* column = B.data() + j * m;
        for (Eigen::Index i = 0; i < m; ++i) r[i] -= column[i] * xj;
      }
    } else {  // the same operations, in the same order
      ForEachAxis(m, [&](auto... i) {
        Scalar sum[] = {r[i]...};
        const Scalar* column = B.data();
        for (Eigen::Index j = 0; j < n; ++j, column += m) {
          const Scalar xj = coefficient(j);
          if (xj == Scalar(0)) continue;
          ((sum[i] -= column[i] * xj), ...);
        }
        ((r[i] = sum[i]), ...);
      });
    }
  });
}

// r ← r − B·x (columns with x_j = 0 skipped).
template <typename Scalar>
inline void SubtractProduct(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B,
                            const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x, Scalar* __restrict r) {
  const Scalar* values = x.data();
  SubtractProductOf(B, [values](Eigen::Index j) { return values[j]; }, r);
}

// b_jᵀv for column j of B and an m-vector v.
template <typename Scalar>
[[gnu::always_inline]] inline Scalar ColumnDot(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B, Eigen::Index j, const Scalar* v) {
  return WithStaticSize(B.rows(), [&](auto m) {
    const Scalar* column = B.data() + j * m;
    Scalar sum = Scalar(0);
    if constexpr (std::is_integral_v<decltype(m)>) {
      for (Eigen::Index i = 0; i < m; ++i) sum += column[i] * v[i];
    } else {
      ForEachAxis(m, [&](auto... i) { ((sum += column[i] * v[i]), ...); });
    }
    return sum;
  });
}

// Σ_i B(i, j)·B(i, k) / c_i for columns j and k of B: b_jᵀΓb_k with Γ = diag(1/c), summed from
// the first axis (H_FF's entries).
template <typename Scalar>
[[gnu::always_inline]] inline Scalar WeightedColumnDot(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B,
                                                       Eigen::Index j, Eigen::Index k, const Scalar* c) {
  return WithStaticSize(B.rows(), [&](auto m) {
    const Scalar* left = B.data() + j * m;
    const Scalar* right = B.data() + k * m;
    Scalar sum = Scalar(0);
    if constexpr (std::is_integral_v<decltype(m)>) {
      for (Eigen::Index i = 0; i < m; ++i) sum += left[i] * right[i] / c[i];
    } else {
      ForEachAxis(m, [&](auto... i) { ((sum += left[i] * right[i] / c[i]), ...); });
    }
    return sum;
  });
}

// x ← (L Lᵀ)⁻¹ x for the factor L Lᵀ of `cholesky` (SmallCholesky after a successful compute()),
// k×k: forward then backward substitution, each row's sum from the first term, then times 1/l_ii
// (double: the k reciprocals are independent, off the critical path) or divided by l_ii (float:
// the rounded reciprocal cost more working-set changes on symmetric thrusters).
template <typename MatrixType>
inline void CholeskySolveInPlace(const SmallCholesky<MatrixType>& cholesky, typename MatrixType::Scalar* x) {
  using Scalar = typename MatrixType::Scalar;
  constexpr bool kReciprocal = std::is_same_v<Scalar, double>;
  const Scalar* L = cholesky.matrixLLT().data();
  const Eigen::Index stride = cholesky.matrixLLT().outerStride();
  WithStaticSize(cholesky.matrixLLT().rows(), [&](auto k) {
    if constexpr (std::is_integral_v<decltype(k)>) {
      const auto finish = [&](Eigen::Index i, Scalar sum) {  // (beyond kMaxAxes: not time-critical)
        return kReciprocal ? sum * (Scalar(1) / L[i + i * stride]) : sum / L[i + i * stride];
      };
      for (Eigen::Index i = 0; i < k; ++i) {  // L y = x
        Scalar sum = x[i];
        for (Eigen::Index p = 0; p < i; ++p) sum -= L[i + p * stride] * x[p];
        x[i] = finish(i, sum);
      }
      for (Eigen::Index i = k - 1; i >= 0; --i) {  // Lᵀ z = y
        Scalar sum = x[i];
        for (Eigen::Index p = i + 1; p < k; ++p) sum -= L[p + i * stride] * x[p];
        x[i] = finish(i, sum);
      }
    } else {  // the same two loops, unrolled
      constexpr int K = decltype(k)::value;
      Scalar inverse[kReciprocal ? K : 1];  // float divides: no reciprocals
      if constexpr (kReciprocal) ForEachAxis(k, [&](auto... i) { ((inverse[i] = Scalar(1) / L[i + i * stride]), ...); });
      const auto finish = [&](auto i, Scalar sum) {
        if constexpr (kReciprocal) {
          return sum * inverse[i];
        } else {
          return sum / L[i + i * stride];
        }
      };
      const auto forward_row = [&](auto row) {  // L y = x, row I = 0, 1, …
        constexpr int I = decltype(row)::value;
        Scalar sum = x[I];
        ForEachAxis(row, [&](auto... p) { ((sum -= L[I + p * stride] * x[p]), ...); });
        x[I] = finish(row, sum);
      };
      const auto backward_row = [&](auto from_last) {  // Lᵀ z = y, row R = K − 1, K − 2, …
        constexpr int R = K - 1 - decltype(from_last)::value;
        Scalar sum = x[R];
        ForEachAxis(from_last, [&](auto... q) { ((sum -= L[(R + 1 + q) + R * stride] * x[R + 1 + q]), ...); });
        x[R] = finish(std::integral_constant<int, R>{}, sum);
      };
      ForEachAxis(k, [&](auto... i) {
        (forward_row(i), ...);
        (backward_row(i), ...);
      });
    }
  });
}

}  // namespace ftalloc::internal
