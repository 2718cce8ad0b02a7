// The pseudo-inverse family (paper eqs. 37–38, and redistribution). Heuristics: they meet the
// demand exactly when no bound is active, and always return commands within the bounds.
#pragma once

#include "ftalloc/allocator.h"
#include "ftalloc/fault_weighted_pseudo_inverse.h"
#include "ftalloc/weighted_pseudo_inverse.h"

namespace ftalloc {

struct PseudoInverseOptions {
  // Eigenvalues λ of B W⁻¹ Bᵀ with λ ≤ rank_tolerance · λ_max are dropped (rank loss); see
  // WeightedPseudoInverse.
  double rank_tolerance = 1e-10;
  // The demand counts as met (status exact) when
  // |(W_v(B u − τ))_i| ≤ demand_tolerance · axis_force_scale_i · max_k w_v,k on every axis
  // (EffectiveProblem::axis_force_scale).
  double demand_tolerance = 1e-9;
};

// u = u_p + B⁺(τ − B u_p) with the plain Moore–Penrose B⁺ = Bᵀ(BBᵀ)⁺: no actuator weights,
// no fault priorities (failed and stuck actuators are still removed). When u leaves the box,
// the step from u_p (clamped into the box) is shortened uniformly until it fits, which keeps
// the direction of the achieved τ. B⁺ is recomputed only when B changes.
class PseudoInverseAllocator final : public Allocator {
 public:
  explicit PseudoInverseAllocator(PseudoInverseOptions options = {});
  std::string_view name() const noexcept override { return "pseudo-inverse"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  PseudoInverseOptions options_;
  WeightedPseudoInverse pseudo_inverse_;
  std::uint64_t pseudo_inverse_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd unit_inverse_weight_;  // n: 1 for free actuators, 0 for removed
  Eigen::VectorXd residual_;             // m
};

// The fault-weighted pseudo-inverse of eq. 37, W = W_u²·diag(exp(1/f − 1)) (eq. 32), with the
// same uniform shortening into the box as PseudoInverseAllocator.
class WeightedPseudoInverseAllocator final : public Allocator {
 public:
  explicit WeightedPseudoInverseAllocator(PseudoInverseOptions options = {});
  std::string_view name() const noexcept override { return "weighted-pseudo-inverse"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  PseudoInverseOptions options_;
  WeightedPseudoInverse pseudo_inverse_;
  std::uint64_t pseudo_inverse_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd residual_;  // m
};

// The paper's clipped pseudo-inverse (eq. 38): u = sat(u_p + B⁺(τ − B u_p)) with the
// fault-weighted B⁺ of eq. 37, each actuator clipped to its own bounds. Scalar = float
// ("clipped-pseudo-inverse-f32"): B⁺ by FaultWeightedPseudoInverse<float> (factored and applied
// in float on the normalised system); the residual τ − B u_p, the clip and the status in double,
// exact at 1024 ε_f = 1.2e-4 of the force scale (DemandTolerance).
template <typename Scalar>
class BasicClippedPseudoInverseAllocator final : public Allocator {
 public:
  explicit BasicClippedPseudoInverseAllocator(PseudoInverseOptions options = {});
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  PseudoInverseOptions options_;
  FaultWeightedPseudoInverse<Scalar> pseudo_inverse_;
  std::uint64_t pseudo_inverse_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd residual_;  // m
};
using ClippedPseudoInverseAllocator = BasicClippedPseudoInverseAllocator<double>;
extern template class BasicClippedPseudoInverseAllocator<double>;
extern template class BasicClippedPseudoInverseAllocator<float>;

struct RedistributedPseudoInverseOptions {
  PseudoInverseOptions pseudo_inverse;
  // Passes of "allocate, fix the saturated actuators at their bounds". Each pass fixes at least
  // one actuator, so n passes always suffice; 0 means n.
  int max_passes = 0;
};

// Redistributed pseudo-inverse: allocate with the fault-weighted B⁺, fix every actuator that
// leaves its bounds at the bound it crossed (a zero inverse weight), re-allocate τ − B u_fixed
// over the others, and repeat until none saturates or none is free; iterations = passes.
// Float: each pass's B⁺ in float (LaterPassPseudoInverse), residuals, saturation test, fixing and
// status in double, exact at 1024 ε_f.
template <typename Scalar>
class BasicRedistributedPseudoInverseAllocator final : public Allocator {
 public:
  explicit BasicRedistributedPseudoInverseAllocator(RedistributedPseudoInverseOptions options = {});
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  RedistributedPseudoInverseOptions options_;
  FaultWeightedPseudoInverse<Scalar> first_pass_;  // cached across cycles: the unreduced B⁺
  std::uint64_t first_pass_id_ = 0;                 // EffectiveProblem::actuators_id of first_pass_'s input
  FaultWeightedPseudoInverse<Scalar> later_pass_;  // recomputed for each reduced actuator set (float: kCod)
  Eigen::VectorXd pass_inverse_weight_;  // n: 0 for fixed actuators
  Eigen::VectorXd residual_;             // m
};
using RedistributedPseudoInverseAllocator = BasicRedistributedPseudoInverseAllocator<double>;
extern template class BasicRedistributedPseudoInverseAllocator<double>;
extern template class BasicRedistributedPseudoInverseAllocator<float>;

}  // namespace ftalloc
