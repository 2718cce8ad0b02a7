// Householder QR for the small, tall systems of the factored pseudo-inverses (n×m with m ≤ 6
// axes, and m×k), written out so that it runs in the caller's storage with no heap allocation
// and in any scalar type. Internal to ftalloc::algorithms.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

namespace ftalloc::internal {

// In-place Householder QR of M, LAPACK's layout: R in the upper triangle (trapezoid when
// rows < cols), the reflectors H_k = I − h_k v_k v_kᵀ, v_k = [0…0, 1, M(k+1:, k)], below it, h_k
// in hcoeff[k] for k < min(rows, cols), so that M_in Π = Q R with Q = H_0 H_1 ⋯ H_{min−1}. With `permutation` (cols entries) the
// columns are pivoted by largest remaining norm (Businger–Golub), and permutation[k] is the
// original column now at k; without it Π = I. |R_kk| is then non-increasing and rank-revealing.
template <typename MatrixType, typename VectorType>
void HouseholderQrInPlace(MatrixType& M, VectorType& hcoeff, int* permutation) {
  using Scalar = typename MatrixType::Scalar;
  const Eigen::Index rows = M.rows(), cols = M.cols();
  if (permutation != nullptr) {
    for (Eigen::Index k = 0; k < cols; ++k) permutation[k] = static_cast<int>(k);
  }
  const Eigen::Index steps = std::min(rows, cols);
  for (Eigen::Index k = 0; k < steps; ++k) {
    if (permutation != nullptr) {  // the remaining column of largest norm moves to k
      Eigen::Index best = k;
      Scalar best_norm = M.col(k).tail(rows - k).squaredNorm();
      for (Eigen::Index j = k + 1; j < cols; ++j) {
        const Scalar norm = M.col(j).tail(rows - k).squaredNorm();
        if (norm > best_norm) best = j, best_norm = norm;
      }
      if (best != k) {
        M.col(k).swap(M.col(best));
        std::swap(permutation[k], permutation[best]);
      }
    }
    const Scalar head = M(k, k);
    const Scalar tail_norm = M.col(k).tail(rows - k - 1).squaredNorm();
    if (tail_norm == Scalar(0)) {  // already triangular in this column: H_k = I
      hcoeff[k] = Scalar(0);
      continue;
    }
    const Scalar norm = std::sqrt(head * head + tail_norm);
    const Scalar beta = head >= Scalar(0) ? -norm : norm;  // R_kk, sign chosen against cancellation
    M.col(k).tail(rows - k - 1) /= head - beta;
    hcoeff[k] = (beta - head) / beta;
    M(k, k) = beta;
    for (Eigen::Index j = k + 1; j < cols; ++j) {  // H_k applied to the remaining columns
      Scalar w = M(k, j) + M.col(k).tail(rows - k - 1).dot(M.col(j).tail(rows - k - 1));
      w *= hcoeff[k];
      M(k, j) -= w;
      M.col(j).tail(rows - k - 1) -= w * M.col(k).tail(rows - k - 1);
    }
  }
}

// x ← H_k x for the reflector k of a HouseholderQrInPlace() result.
template <typename MatrixType, typename VectorType, typename XType>
void ApplyReflector(const MatrixType& M, const VectorType& hcoeff, Eigen::Index k, XType& x) {
  using Scalar = typename MatrixType::Scalar;
  if (hcoeff[k] == Scalar(0)) return;
  const Eigen::Index tail = M.rows() - k - 1;
  Scalar w = x[k] + M.col(k).tail(tail).dot(x.tail(tail));
  w *= hcoeff[k];
  x[k] -= w;
  x.tail(tail) -= w * M.col(k).tail(tail);
}

// x ← Q x (x has M.rows() entries).
template <typename MatrixType, typename VectorType, typename XType>
void ApplyQ(const MatrixType& M, const VectorType& hcoeff, XType& x) {
  for (Eigen::Index k = std::min(M.rows(), M.cols()) - 1; k >= 0; --k) ApplyReflector(M, hcoeff, k, x);
}

// x ← Qᵀ x.
template <typename MatrixType, typename VectorType, typename XType>
void ApplyQTranspose(const MatrixType& M, const VectorType& hcoeff, XType& x) {
  for (Eigen::Index k = 0; k < std::min(M.rows(), M.cols()); ++k) ApplyReflector(M, hcoeff, k, x);
}

}  // namespace ftalloc::internal
