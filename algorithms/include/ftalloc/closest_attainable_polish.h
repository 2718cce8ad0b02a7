// SLS stage 1's closest attainable τ*, made exact for stage 1's final working set.
#pragma once

#include <Eigen/Core>

#include "ftalloc/box_active_set.h"
#include "ftalloc/free_column_qr.h"
#include "ftalloc/scalar_types.h"

namespace ftalloc {

// Stage 1 of SLS (sls_solver.h) finds τ* = B u₁ by a penalty problem, which resolves τ* only to
// its regularisation ε: along a weak direction of B (σ_min²/σ_max² ~ ε on a cond-1e6 B) the
// penalty's miss τ − Bu₁ = Γ⁻¹λ is not small at all, and different starts (warm, cold) end at
// different u₁ within it, so stage 2 — MIN-NORM on Bu = τ*, whose answer moves by cond(B) times
// a shift of τ* — answers differently.
//
// The lexicographic problem's first stage, min ‖W_v(Bu − τ)‖ over the box, has for a working set
// (free F, held X at their bounds, immobile ones at u_p) the minimiser over u_F without bounds
//   τ* = B_X u_X + B_F u_F,  W_v B_F u_F = P (W_v(τ − B_X u_X)),
// P the orthogonal projector onto range(W_v B_F): a least-squares problem, solved exactly (to
// rounding) by the column-pivoted QR of A = diag(√d₁,F)(W_v B_F)ᵀ (FreeColumnQr; d₁ sets only
// which of the many u_F is taken: the least D₁-norm correction of u₁). From u₁ that is
//   u = u₁ + δ,  δ_F = argmin ‖D₁^½ δ_F‖ among the least-squares solutions of W_v B_F δ_F = W_v(τ − Bu₁).
// u is stage 1's answer exactly (the convex stage 1's KKT conditions, so τ* is THE closest
// attainable point, unique since the attainable set is convex) when
//   (1) u stays in the box,
//   (2) ν = W_v²(τ − Bu) is orthogonal to the free columns, b_jᵀν = 0 (by the projection), and
//   (3) the held actuators are held by the demand: b_jᵀν ≥ 0 at ū, ≤ 0 at u̲ (the gradient
//       −Bᵀν of ½‖W_v(Bu − τ)‖² points out of the box),
// each to rounding (cosine of ‖b_j‖‖ν‖, plus the rounding of τ − Bu). Where (1) or (3) fails the
// penalty picked a working set near but not at the exact one (a held actuator whose b_jᵀν is
// below the penalty's resolution, on a nearly rank-deficient B): the polish continues as the
// primal active set of the exact stage 1 (bounded least squares, as Lawson–Hanson's BVLS) from
// there — the step δ shortened at the first bound it meets, which is then held; at a full step
// the held actuator with the most inward b_jᵀν released — until (1)–(3) hold, for at most n + 4
// working-set changes. When (2) fails (B_F beyond what the QR resolves) or the cap is reached
// nothing is changed and the caller keeps the penalty's τ*.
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
