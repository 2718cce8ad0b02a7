// The fault-weighted pseudo-inverse allocator (eq. 37, with the uniform shortening into the
// box of WeightedPseudoInverseAllocator) over each factorization of FactoredPseudoInverse, in
// double or float. Registered as "<method>-pseudo-inverse" and "<method>-pseudo-inverse-f32";
// with W = I (PseudoInverseWeights::kUnit) and kPrecomputed in float as "pseudo-inverse-f32".
#pragma once

#include <cstdint>
#include <limits>

#include "ftalloc/allocator.h"
#include "ftalloc/demand_met.h"
#include "ftalloc/factored_pseudo_inverse.h"
#include "ftalloc/pseudo_inverse.h"

namespace ftalloc {

// The W of eq. 37 the allocator uses.
enum class PseudoInverseWeights {
  kFault,  // W = W_u²·diag(exp(1/f − 1)) (eq. 32): EffectiveProblem::inverse_weight
  // W = I over the free actuators (failed and stuck ones removed, inverse weight 0): the plain
  // Moore–Penrose B⁺ = Bᵀ(BBᵀ)⁺ of PseudoInverseAllocator ("pseudo-inverse"), which ignores
  // W_u and the fault priorities. Named "pseudo-inverse" / "pseudo-inverse-f32" whatever the
  // method; registered in float with kPrecomputed (the double one is PseudoInverseAllocator).
  kUnit,
};

// u = u_p + B⁺(τ − B u_p), B⁺ of eq. 37 (W = W_u²·diag(exp(1/f − 1)), eq. 32, or I: `weights`) by
// `method`, then shortened uniformly into the box from clamp(u_p) (keeps τ_achieved's direction).
// Float: factorization and solve in float, residual, box and status in double (docs/float32.md).
// Rank threshold on singular values √(options.rank_tolerance) (1e-10 → 1e-5), raised to the
// method's floor (RankThreshold); a rank loss sets Solution::rank and names the dropped axes.
template <typename Scalar>
class FactoredPseudoInverseAllocator final : public Allocator {
 public:
  explicit FactoredPseudoInverseAllocator(PseudoInverseMethod method,
                                          PseudoInverseWeights weights = PseudoInverseWeights::kFault,
                                          PseudoInverseOptions options = {});
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

  const FactoredPseudoInverse<Scalar>& pseudo_inverse() const { return pseudo_inverse_; }

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  // The inverse weights B⁺ is factored with: the problem's (kFault) or unit_inverse_weight_.
  const Eigen::VectorXd& InverseWeight(const EffectiveProblem& problem);

  PseudoInverseMethod method_;
  PseudoInverseWeights weights_;
  PseudoInverseOptions options_;
  FactoredPseudoInverse<Scalar> pseudo_inverse_;
  // kPrecomputed: the EffectiveProblem::actuators_id B⁺ was formed for (its byte comparison of B
  // and W⁻¹ would find them equal).
  std::uint64_t factored_id_ = 0;
  Eigen::VectorXd unit_inverse_weight_;  // n, kUnit: 1 for free actuators, 0 for removed
  Eigen::VectorXd residual_;             // m
  Eigen::VectorXd step_;                 // n
};

extern template class FactoredPseudoInverseAllocator<double>;
extern template class FactoredPseudoInverseAllocator<float>;

}  // namespace ftalloc
