// MIN-NORM's equality subproblem over the free actuators, by an orthogonal factorization.
#pragma once

#include <Eigen/Core>

#include "scalar_types.h"

namespace ftalloc {

// For the free actuators F (D = diag(1/d), d > 0): min ½(u_F − u_p,F)ᵀD_F(u_F − u_p,F) s.t.
// B_F(u_F − u_p,F) = r, i.e. min ‖z‖ s.t. Aᵀz = r, z = D_F^½(u_F − u_p,F), A = diag(√d_F)B_Fᵀ, by
// column-pivoted Householder QR: backward stable, where the normal equations S = AᵀA square cond(B).
// WLS (c = diag(Γ⁻¹) > 0) stacks A = [diag(√d_F)B_Fᵀ; diag(√c)], so S = Γ⁻¹ + B_F D_F⁻¹B_Fᵀ = AᵀA.
// λ is the minimum-norm multiplier. See docs/min-norm-and-sls.md, 'The equality subproblem by QR'.
// Allocation-free after Resize(); instantiated for double and float in free_column_qr.cpp.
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
