// "pseudo-inverse-qp-f32": the paper's two-stage method (eqs. 37–42) in float32 — the
// fault-weighted pseudo-inverse of eq. 37 by FactoredPseudoInverse<float> (kEigen, the method of
// weighted-pseudo-inverse), then the correction QP by BasicSlsSolver<float> through
// FloatBoundary.
#pragma once

#include "ftalloc/active_set.h"
#include "ftalloc/factored_pseudo_inverse.h"
#include "ftalloc/pseudo_inverse.h"

namespace ftalloc {

// As PseudoInverseQpAllocator: T = u_p + B⁺(τ − B u_p) (eq. 37, in float on the normalised
// system), T_sat = sat(T) (eq. 38, in double), then the correction M of
//   min ½ Mᵀ W M  s.t.  B M = τ − B T_sat,  u̲ − T_sat ≤ M ≤ ū − T_sat  (eqs. 39–42)
// normalised and solved in float, clamped into its double box; u = T_sat + M, clamped into the
// box; the status in double at the float demand tolerance 1024 ε_f (DemandTolerance).
class PseudoInverseQpF32Allocator final : public Allocator {
 public:
  explicit PseudoInverseQpF32Allocator(ActiveSetSlsOptions options = ActiveSetSlsOptionsFor<float>());
  std::string_view name() const noexcept override { return "pseudo-inverse-qp-f32"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  ActiveSetSlsOptions options_;
  FactoredPseudoInverse<float> pseudo_inverse_;
  BasicSlsSolver<float> correction_solver_;
  FloatBoundary boundary_;
  Eigen::VectorXd residual_;                       // m
  Eigen::VectorXd step_;                           // n, B⁺(τ − B u_p)
  Eigen::VectorXd saturated_;                      // n, T_sat
  Eigen::VectorXd correction_tau_;                 // m, τ − B T_sat
  Eigen::VectorXd correction_lower_, correction_upper_, correction_preferred_;  // n
  Eigen::VectorXd correction_command_;             // n, M
  ScalarTypes<float>::Vector scaled_command_;      // n, M' (normalised, float)
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
};

}  // namespace ftalloc
