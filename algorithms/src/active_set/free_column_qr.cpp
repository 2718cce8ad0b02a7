#include "free_column_qr.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc {

template <typename Scalar>
void BasicFreeColumnQr<Scalar>::Resize(int axes, int actuators) {
  a_.resize(actuators + axes, axes);
  root_d_.resize(actuators);
  row_actuator_.resize(actuators);
  z_.resize(actuators + axes);
  for (AxisVector* v : {&beta_, &norm2_, &y_, &x_, &inconsistency_}) v->resize(axes);
  permutation_.resize(axes);
  basis_.resize(axes, axes);
  triangle_.resize(axes, axes);
  rows_ = actuator_rows_ = rank_ = 0;
}

template <typename Scalar>
int BasicFreeColumnQr<Scalar>::Factor(const Matrix& B, const Vector& d, const Eigen::Matrix<bool, Eigen::Dynamic, 1>& free,
                                      double rank_tolerance, const Vector* inverse_demand_weight) {
  const int m = static_cast<int>(B.rows());
  rows_ = 0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (!free[j] || !(d[j] >= std::numeric_limits<Scalar>::min())) continue;
    const Scalar root = std::sqrt(d[j]);
    for (int i = 0; i < m; ++i) a_(rows_, i) = root * B(i, j);  // row = √d_j b_jᵀ
    root_d_[rows_] = root;
    row_actuator_[rows_] = static_cast<int>(j);
    ++rows_;
  }
  actuator_rows_ = rows_;
  if (inverse_demand_weight != nullptr) {
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < m; ++i) a_(rows_, i) = i == r ? std::sqrt((*inverse_demand_weight)[i]) : Scalar(0);
      ++rows_;
    }
  }
  for (int i = 0; i < m; ++i) permutation_[i] = i;
  const int p = rows_;
  Scalar largest = 0.0;  // ‖largest column of A‖: the reference of the rank test
  rank_ = 0;
  for (int k = 0; k < std::min(p, m); ++k) {
    // Pivot: the remaining column of largest norm (recomputed, not downdated: m ≤ 6).
    int pivot = k;
    for (int c = k; c < m; ++c) {
      Scalar sum = 0.0;
      for (int i = k; i < p; ++i) sum += a_(i, c) * a_(i, c);
      norm2_[c] = sum;
      if (sum > norm2_[pivot]) pivot = c;
    }
    const Scalar remaining = std::sqrt(norm2_[pivot]);
    if (k == 0) largest = remaining;
    if (!(remaining > rank_tolerance * largest) || remaining == 0.0) break;
    if (pivot != k) {
      for (int i = 0; i < p; ++i) std::swap(a_(i, k), a_(i, pivot));
      std::swap(permutation_[k], permutation_[pivot]);
    }
    // Householder reflector H = I − β v vᵀ, v = [1; v_tail], taking A(k:p, k) to [ν; 0].
    const Scalar alpha = a_(k, k);
    Scalar tail2 = 0.0;
    for (int i = k + 1; i < p; ++i) tail2 += a_(i, k) * a_(i, k);
    if (tail2 == 0.0) {
      beta_[k] = 0.0;  // already upper triangular in this column
    } else {
      const Scalar nu = -std::copysign(std::hypot(alpha, std::sqrt(tail2)), alpha);
      beta_[k] = (nu - alpha) / nu;
      const Scalar scale = 1.0 / (alpha - nu);
      for (int i = k + 1; i < p; ++i) a_(i, k) *= scale;
      a_(k, k) = nu;
      for (int c = k + 1; c < m; ++c) {
        Scalar s = a_(k, c);
        for (int i = k + 1; i < p; ++i) s += a_(i, k) * a_(i, c);
        s *= beta_[k];
        a_(k, c) -= s;
        for (int i = k + 1; i < p; ++i) a_(i, c) -= s * a_(i, k);
      }
    }
    ++rank_;
  }
  if (rank_ < m && rank_ > 0) {
    // M = P[R₁₁ R₁₂]ᵀ: column i is row i of R, back in axis order. Gram–Schmidt twice
    // ("twice is enough", Giraud et al. 2005) gives M = U T with U orthonormal.
    triangle_.setZero();
    for (int i = 0; i < rank_; ++i) {
      for (int r = 0; r < m; ++r) x_[r] = 0.0;
      for (int c = i; c < m; ++c) x_[permutation_[c]] = a_(i, c);
      for (int pass = 0; pass < 2; ++pass) {
        for (int l = 0; l < i; ++l) {
          Scalar t = 0.0;
          for (int r = 0; r < m; ++r) t += basis_(r, l) * x_[r];
          for (int r = 0; r < m; ++r) x_[r] -= t * basis_(r, l);
          triangle_(l, i) += t;
        }
      }
      Scalar norm = 0.0;
      for (int r = 0; r < m; ++r) norm += x_[r] * x_[r];
      norm = std::sqrt(norm);
      triangle_(i, i) = norm;
      for (int r = 0; r < m; ++r) basis_(r, i) = x_[r] / norm;
    }
  }
  return rank_;
}

template <typename Scalar>
void BasicFreeColumnQr<Scalar>::Solve(const AxisVector& r, Vector& step, AxisVector& lambda) {
  const int m = static_cast<int>(r.size());
  const int k = rank_;
  inconsistency_ = r;
  if (k == m) {
    // R₁₁ᵀ y = Pᵀr (forward substitution; R is in the upper triangle of a_): every r is reached.
    for (int i = 0; i < k; ++i) {
      Scalar sum = r[permutation_[i]];
      for (int l = 0; l < i; ++l) sum -= a_(l, i) * y_[l];
      y_[i] = sum / a_(i, i);
    }
    inconsistency_.setZero(m);
  } else {
    // Aᵀz = M y with M = P[R₁₁ R₁₂]ᵀ = U T: the least-squares y = T⁻¹Uᵀr, which meets r
    // exactly when r is in the range of B_F; the rest, (I − UUᵀ)r, is the inconsistency.
    for (int i = 0; i < k; ++i) {
      x_[i] = basis_.col(i).dot(r);
      inconsistency_ -= x_[i] * basis_.col(i);
    }
    for (int i = k - 1; i >= 0; --i) {
      Scalar sum = x_[i];
      for (int l = i + 1; l < k; ++l) sum -= triangle_(i, l) * y_[l];
      y_[i] = sum / triangle_(i, i);
    }
  }
  // z = Q [y; 0] = H₀ H₁ ⋯ H_{k−1} [y; 0].
  for (int i = 0; i < rows_; ++i) z_[i] = i < k ? y_[i] : 0.0;
  for (int h = k - 1; h >= 0; --h) {
    if (beta_[h] == 0.0) continue;
    Scalar s = z_[h];
    for (int i = h + 1; i < rows_; ++i) s += a_(i, h) * z_[i];
    s *= beta_[h];
    z_[h] -= s;
    for (int i = h + 1; i < rows_; ++i) z_[i] -= s * a_(i, h);
  }
  for (int i = 0; i < actuator_rows_; ++i) step[row_actuator_[i]] = root_d_[i] * z_[i];  // u − u_p = D^-½ z
  // λ with [R₁₁ R₁₂] Pᵀλ = y: full rank, Pᵀλ = R₁₁⁻¹y; else the minimum-norm λ = U T⁻ᵀ y.
  lambda.setZero(m);
  if (k == m) {
    for (int i = k - 1; i >= 0; --i) {
      Scalar sum = y_[i];
      for (int l = i + 1; l < k; ++l) sum -= a_(i, l) * x_[l];
      x_[i] = sum / a_(i, i);
    }
    for (int i = 0; i < k; ++i) lambda[permutation_[i]] = x_[i];
    return;
  }
  for (int i = 0; i < k; ++i) {
    Scalar sum = y_[i];
    for (int l = 0; l < i; ++l) sum -= triangle_(l, i) * x_[l];
    x_[i] = sum / triangle_(i, i);
  }
  for (int i = 0; i < k; ++i) lambda += x_[i] * basis_.col(i);
}

template <typename Scalar>
void BasicFreeColumnQr<Scalar>::RemoveRange(AxisVector& direction) const {
  const int m = static_cast<int>(direction.size());
  if (rank_ == m) {
    direction.setZero();  // B_F spans every axis
    return;
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (int l = 0; l < rank_; ++l) direction -= basis_.col(l).dot(direction) * basis_.col(l);
  }
}

template class BasicFreeColumnQr<double>;
template class BasicFreeColumnQr<float>;

}  // namespace ftalloc
