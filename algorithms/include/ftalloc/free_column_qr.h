// MIN-NORM's equality subproblem over the free actuators, by an orthogonal factorization.
#pragma once

#include <Eigen/Core>

#include "ftalloc/scalar_types.h"

namespace ftalloc {

// For the free actuators F of a working set (D = diag(1/d), d > 0):
//   min ½(u_F − u_p,F)ᵀ D_F (u_F − u_p,F)  s.t.  B_F (u_F − u_p,F) = r.
// With z = D_F^½(u_F − u_p,F) and A = D_F^-½ B_Fᵀ = diag(√d_F) B_Fᵀ (|F|×m) it is
//   min ‖z‖  s.t.  Aᵀz = r,
// solved from Householder QR with column pivoting, A P = Q R (Golub & Van Loan §5.4.1): z =
// Q [R₁₁⁻ᵀ(Pᵀr)₁..ₖ; 0]. That is backward stable — B u meets τ to the rounding of ‖B‖‖u‖
// whatever B's condition number — where the normal equations S = AᵀA = B_F D_F⁻¹ B_Fᵀ square
// it: at cond(B) ≈ 1e7 they miss an attainable τ by 1e-9 of the force scale.
// The multiplier λ with u_F − u_p,F = D_F⁻¹B_Fᵀλ is returned as the minimum-norm one (unique
// when B_F has rank m; on a rank-deficient B_F from the rows of R that were kept).
// WLS's subproblem is the same with the demand's inverse weights c = diag(Γ⁻¹) > 0 (box_active_set.h):
//   min ½(u_F − u_p,F)ᵀ D_F (u_F − u_p,F) + ½ eᵀΓe,  e = r − B_F(u_F − u_p,F),
// whose multiplier λ = Γe solves Sλ = r with S = Γ⁻¹ + B_F D_F⁻¹ B_Fᵀ = AᵀA for the stacked
// A = [diag(√d_F) B_Fᵀ; diag(√c)] ((|F|+m)×m), and z = Aλ is again the minimum-norm solution of
// Aᵀz = r: its first |F| entries give u_F − u_p,F = D_F^-½ z_F. Factoring A rather than S
// halves the condition number's exponent: a direction of S at 5e-6 of its largest eigenvalue
// (below float's rounding of S) is one at 2.2e-3 of A's largest singular value (well above it).
// Sized once by Resize(); Factor() and Solve() allocate nothing. In double or float (the
// "-f32" allocators), instantiated for both in free_column_qr.cpp.
template <typename Scalar>
class BasicFreeColumnQr {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;
  using AxisMatrix = typename ScalarTypes<Scalar>::AxisMatrix;

  void Resize(int axes, int actuators);

  // Factors A for the actuators with free[j] and d[j] ≥ the smallest normal Scalar (the others
  // stay at u_p); with inverse_demand_weight (c, m entries ≥ 0) the rows diag(√c) are stacked
  // under them (WLS). A column of A P whose remaining norm, after the Householder steps before
  // it, is at most rank_tolerance × the largest column norm is dependent: rank() stops there.
  int Factor(const Matrix& B, const Vector& d, const Eigen::Matrix<bool, Eigen::Dynamic, 1>& free,
             double rank_tolerance, const Vector* inverse_demand_weight = nullptr);

  // For r (m): step_j = u_j − u_p,j for each factored actuator (other entries untouched) and
  // λ (m). When r is outside the range of B_F (rank-deficient), the step is the least-squares
  // one of least norm, and inconsistency() holds what it cannot produce.
  void Solve(const AxisVector& r, Vector& step, AxisVector& lambda);
  // r − B_F·step of the last Solve(): the part of r orthogonal to the range of B_F (0 at full rank).
  const AxisVector& inconsistency() const { return inconsistency_; }

  // Removes from `direction` its component in the range of B_F (to the rank tolerance).
  void RemoveRange(AxisVector& direction) const;

  int rank() const { return rank_; }

 private:
  Matrix a_;                         // (|F| (+ m))×m in the top rows: Householder vectors below R
  Vector root_d_;                    // |F|, √d of each row's actuator
  Eigen::VectorXi row_actuator_;     // |F|, the actuator of each row
  AxisVector beta_;                  // m, Householder coefficients
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1> permutation_;  // column k of AP is axis permutation_[k]
  AxisVector norm2_;                 // m, remaining squared column norms (scratch)
  AxisVector y_, x_;                 // m, scratch
  AxisVector inconsistency_;         // m
  Vector z_;                         // |F| (+ m), scratch
  // Rank-deficient only: M = P[R₁₁ R₁₂]ᵀ = U T (m×k, U orthonormal, T upper triangular).
  AxisMatrix basis_, triangle_;
  int rows_ = 0;           // of A: the actuator rows, then the m rows diag(√c) when regularised
  int actuator_rows_ = 0;  // |F|
  int rank_ = 0;
};

extern template class BasicFreeColumnQr<double>;
extern template class BasicFreeColumnQr<float>;
using FreeColumnQr = BasicFreeColumnQr<double>;

}  // namespace ftalloc
