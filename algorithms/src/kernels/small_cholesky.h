// Cholesky factorisation of the small SPD systems of the active sets (S = Γ⁻¹ + B_F D_F B_Fᵀ,
// m ≤ 6; the primal H_FF, |F| ≤ m), and the rank-one update that assembles S, without the
// dynamic-size overhead of Eigen::LLT (several times the arithmetic at these sizes). The same
// operations, in the same order, as Eigen 3.4's unblocked LLT: bit for bit Eigen's factor
// (small_cholesky_test checks it).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "static_size.h"

namespace ftalloc {

// Lower triangle of S ← S + α·v vᵀ: S(i,j) += (α v_j) v_i for i ≥ j (Eigen's
// selfadjoint_rank1_update, in its rounding). S column-major k×k, v of length k.
template <typename MatrixType>
inline void AddSymmetricRankOne(MatrixType& S, const typename MatrixType::Scalar* __restrict v,
                                typename MatrixType::Scalar alpha) {
  using Scalar = typename MatrixType::Scalar;
  Scalar* __restrict s = S.data();  // v is not part of S: the compiler may pair the updates
  const Eigen::Index stride = S.outerStride();
  internal::WithStaticSize(S.rows(), [&](auto k) {
    if constexpr (std::is_integral_v<decltype(k)>) {
      for (Eigen::Index j = 0; j < k; ++j) {
        const Scalar scaled = alpha * v[j];
        for (Eigen::Index i = j; i < k; ++i) s[i + j * stride] += scaled * v[i];
      }
    } else {  // the same loops, unrolled (internal::ForEachAxis)
      constexpr int K = decltype(k)::value;
      const auto update_column = [&](auto column) {  // j = column: S(i, j) += (α v_j) v_i, i ≥ j
        constexpr int J = decltype(column)::value;
        const Scalar scaled = alpha * v[J];
        internal::ForEachAxis(std::integral_constant<int, K - J>{},
                              [&](auto... q) { ((s[(J + q) + J * stride] += scaled * v[J + q]), ...); });
      };
      internal::ForEachAxis(k, [&](auto... j) { (update_column(j), ...); });
    }
  });
}

// A = L Lᵀ with L in the lower triangle (the strict upper triangle is left as it was, as
// Eigen::LLT leaves it). Drop-in for the part of Eigen::LLT the active sets use: compute(),
// info(), matrixLLT().
template <typename MatrixType>
class SmallCholesky {
 public:
  using Scalar = typename MatrixType::Scalar;

  SmallCholesky& compute(const MatrixType& a) {
    factor_ = a;
    success_ = FactorInPlace();
    return *this;
  }
  Eigen::ComputationInfo info() const { return success_ ? Eigen::Success : Eigen::NumericalIssue; }
  const MatrixType& matrixLLT() const { return factor_; }

  // L's lower triangle with the diagonal, column by column: k(k+1)/2 entries for a k×k factor.
  static constexpr Eigen::Index PackedSize(Eigen::Index k) { return k * (k + 1) / 2; }
  void PackLower(Scalar* packed) const {
    CopyLower(factor_.rows(), [&](Eigen::Index at, Eigen::Index entry) { packed[at] = factor_.data()[entry]; });
  }
  // The successful k×k factor PackLower() wrote, the same bits (the strict upper triangle,
  // which no solve reads, is left as it was).
  void UnpackLower(const Scalar* packed, Eigen::Index k) {
    factor_.resize(k, k);
    CopyLower(k, [&](Eigen::Index at, Eigen::Index entry) { factor_.data()[entry] = packed[at]; });
    success_ = true;
  }

 private:
  // Column k: l_kk = √(a_kk − Σ_{p<k} l_kp²), then l_ik = (a_ik − Σ_{p<k} l_ip l_kp) / l_kk for
  // i > k. Each sum runs p = 0, 1, … as Eigen's do (its squared norm of a strided row, and its
  // GEMV kernel's accumulator that starts at 0 and is then subtracted). Fails where a pivot
  // is ≤ 0, as Eigen's does (a NaN pivot passes that test, as in Eigen).
  bool FactorInPlace() {
    Scalar* a = factor_.data();
    const Eigen::Index stride = factor_.outerStride();
    return internal::WithStaticSize(factor_.rows(), [&](auto size) {
      if constexpr (std::is_integral_v<decltype(size)>) {
        for (Eigen::Index k = 0; k < size; ++k) {
          Scalar x = a[k + k * stride];
          if (k > 0) {
            Scalar squares = a[k] * a[k];
            for (Eigen::Index p = 1; p < k; ++p) squares += a[k + p * stride] * a[k + p * stride];
            x -= squares;
          }
          if (x <= Scalar(0)) return false;
          x = std::sqrt(x);
          a[k + k * stride] = x;
          for (Eigen::Index i = k + 1; i < size; ++i) {
            if (k > 0) {
              Scalar sum = Scalar(0);
              for (Eigen::Index p = 0; p < k; ++p) sum += a[i + p * stride] * a[k + p * stride];
              a[i + k * stride] -= sum;
            }
            a[i + k * stride] /= x;
          }
        }
        return true;
      } else {  // the same loops, unrolled (internal::ForEachAxis); && stops at a failed pivot
        constexpr int kSize = decltype(size)::value;
        const auto factor_column = [&](auto column) -> bool {
          constexpr int K = decltype(column)::value;
          Scalar x = a[K + K * stride];
          if constexpr (K > 0) {
            Scalar squares = a[K] * a[K];
            internal::ForEachAxis(std::integral_constant<int, K - 1>{}, [&](auto... q) {
              ((squares += a[K + (q + 1) * stride] * a[K + (q + 1) * stride]), ...);
            });
            x -= squares;
          }
          if (x <= Scalar(0)) return false;
          x = std::sqrt(x);
          a[K + K * stride] = x;
          const auto below = [&](auto offset) {  // row i = K + 1 + offset
            const Eigen::Index i = K + 1 + decltype(offset)::value;
            if constexpr (K > 0) {
              Scalar sum = Scalar(0);
              internal::ForEachAxis(std::integral_constant<int, K>{},
                                    [&](auto... p) { ((sum += a[i + p * stride] * a[K + p * stride]), ...); });
              a[i + K * stride] -= sum;
            }
            a[i + K * stride] /= x;
          };
          internal::ForEachAxis(std::integral_constant<int, kSize - 1 - K>{}, [&](auto... r) { (below(r), ...); });
          return true;
        };
        return internal::ForEachAxis(size, [&](auto... k) { return (factor_column(k) && ...); });
      }
    });
  }

  // copy(at, entry) for the k(k+1)/2 lower entries: `at` their packed index, `entry` their index
  // in factor_'s storage; unrolled at the sizes WithStaticSize lists.
  template <typename Copy>
  void CopyLower(Eigen::Index k, Copy&& copy) const {
    const Eigen::Index stride = factor_.outerStride();
    internal::WithStaticSize(k, [&](auto size) {
      if constexpr (std::is_integral_v<decltype(size)>) {
        Eigen::Index at = 0;
        for (Eigen::Index j = 0; j < size; ++j) {
          for (Eigen::Index i = j; i < size; ++i) copy(at++, i + j * stride);
        }
      } else {
        constexpr int K = decltype(size)::value;
        const auto column = [&](auto j) {
          constexpr int J = decltype(j)::value;
          constexpr int kFirst = J * K - J * (J - 1) / 2;  // packed index of L(J, J)
          internal::ForEachAxis(std::integral_constant<int, K - J>{},
                                [&](auto... q) { (copy(kFirst + q, (J + q) + J * stride), ...); });
        };
        internal::ForEachAxis(size, [&](auto... j) { (column(j), ...); });
      }
    });
  }

  MatrixType factor_;
  bool success_ = false;
};

}  // namespace ftalloc
