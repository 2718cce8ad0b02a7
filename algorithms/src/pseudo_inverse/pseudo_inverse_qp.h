// "pseudo-inverse-qp" and "pseudo-inverse-qp-f32": the paper's two-stage method (eqs. 37–42).
#pragma once

#include "active_set.h"
#include "cold.h"
#include "factored_pseudo_inverse.h"
#include "pseudo_inverse.h"

namespace ftalloc {

// T = u_p + B⁺(τ − Bu_p) with the fault-weighted B⁺ of eq. 37; T_sat = sat(T) (eq. 38); then the
// correction M of
//   min ½ Mᵀ W M  s.t.  B M = τ − B T_sat,  u̲ − T_sat ≤ M ≤ ū − T_sat  (eqs. 39–42)
// by SlsSolver, u = T_sat + M. We read the garbled eq. 40 as this equality and the objective as
// weighted by the same fault weights W as eq. 37 (the paper's W = I when healthy). B(T + M) = τ
// whenever the correction problem is feasible; otherwise M is its SLS answer (best-effort).
// Not MIN-NORM optimal in general (it minimises ‖M‖, not ‖u‖): a heuristic.
// Float: B⁺ by kEigen in float on the normalised system, T_sat in double; M normalised and solved
// in float through FloatBoundary, clamped into its double box; u clamped into the box; the status
// in double at the float demand tolerance 1024 ε_f (DemandTolerance).
template <typename Scalar>
class BasicPseudoInverseQpAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit BasicPseudoInverseQpAllocator(ActiveSetSlsOptions options = ActiveSetSlsOptionsFor<Scalar>());
  FTALLOC_COLD ~BasicPseudoInverseQpAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  // Whether B u = τ to rounding (kRoundingTolerance of the terms of Bu); uses residual_. Float:
  // always (1e-12 is below ε_f; DemandMet alone decides).
  bool MeetsToRounding(const EffectiveProblem& problem, const Eigen::VectorXd& u);
  // M of eqs. 39–42 from the correction_* problem, and the answer (FinishCorrection). Double: on
  // the problem as it is; float: through FloatBoundary (pseudo_inverse_qp_f32.cpp).
  Status SolveCorrection(const EffectiveProblem& problem, int clipped, Solution* solution);
  static constexpr double kRoundingTolerance = 1e-12;

  ActiveSetSlsOptions options_;
  FactoredPseudoInverse<Scalar> pseudo_inverse_;
  BasicSlsSolver<Scalar> correction_solver_;
  FloatBoundary boundary_;                         // float only
  Eigen::VectorXd residual_;                       // m
  Eigen::VectorXd column_size_;                    // n, ‖b_j‖∞ of the B of the cached B⁺ (double)
  Eigen::VectorXd saturated_;                      // n, T_sat
  Eigen::VectorXd correction_tau_;                 // m, τ − B T_sat
  Eigen::VectorXd correction_lower_, correction_upper_, correction_preferred_;  // n
  Eigen::VectorXd correction_command_;             // n, M
  ScalarTypes<float>::Vector scaled_command_;      // n, M' (normalised, float only)
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
};
template <> Status BasicPseudoInverseQpAllocator<double>::SolveCorrection(const EffectiveProblem&, int, Solution*);
template <> Status BasicPseudoInverseQpAllocator<float>::SolveCorrection(const EffectiveProblem&, int, Solution*);
using PseudoInverseQpAllocator = BasicPseudoInverseQpAllocator<double>;
extern template class BasicPseudoInverseQpAllocator<double>;
extern template class BasicPseudoInverseQpAllocator<float>;

}  // namespace ftalloc
