// SLS stage 1's closest attainable τ*, made exact for stage 1's final working set.
#pragma once

#include <Eigen/Core>

#include "box_active_set.h"
#include "free_column_qr.h"
#include "scalar_types.h"

namespace ftalloc {

// SLS stage 1's τ* made exact: the penalty resolves τ* only to its ε, so along B's weak
// directions warm and cold starts would differ. For stage 1's working set (free F, held X):
//   τ* = B_X u_X + B_F u_F,  W_v B_F u_F = P_range(W_v B_F) W_v(τ − B_X u_X),
// by column-pivoted QR of diag(√d₁,F)(W_v B_F)ᵀ (the least D₁-norm correction δ of u₁).
// u = u₁ + δ is exact when (1) u is in the box, (2) b_jᵀν = 0 on F, (3) b_jᵀν ≥ 0 at ū, ≤ 0 at u̲
// on X (ν = W_v²(τ − Bu)), each to rounding; where (1) or (3) fails, bounded least squares (BVLS)
// continues for ≤ n + 4 changes. See docs/min-norm-and-sls.md, 'Stage 1'.
template <typename Scalar>
class BasicClosestAttainablePolish {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;
  using State = Eigen::Matrix<BoundState, Eigen::Dynamic, 1>;

  // Sizes the workspace; Polish() allocates nothing afterwards.
  void Resize(int axes, int actuators);

  // u, state: stage 1's answer (in the box) and working set in, the exact stage-1 answer and its
  // working set out when true (untouched when false). d₁: stage 1's
  // inverse actuator weights (0: immobile, stays at u_p). rank_tolerance as FreeColumnQr's,
  // cosine for checks (2) and (3), bound_tolerance (of the range) the rounding a corrected
  // command may leave beyond its bound (clamped onto it).
  bool Polish(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
              const Vector& d, const Vector& demand_weight, State& state, double rank_tolerance,
              double cosine, double bound_tolerance, Vector& u);

  // After a true Polish(): rank of W_v B_F (m: τ itself is produced, τ* = τ).
  int rank() const { return qr_.rank(); }

 private:
  BasicFreeColumnQr<Scalar> qr_;
  Matrix weighted_B_;                           // m×n, W_v B
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free_;  // n, stage 1's free set
  Vector step_;                                 // n, δ
  Vector current_;                              // n, the iterate, from u₁
  State working_;                               // n, its working set
  AxisVector residual_;                         // m, W_v(τ − Bu₁)
  AxisVector lambda_;                           // m, (unused multiplier of the least-squares solve)
  AxisVector normal_;                           // m, ν = W_v²(τ − Bu)
};

extern template class BasicClosestAttainablePolish<double>;
extern template class BasicClosestAttainablePolish<float>;

}  // namespace ftalloc
