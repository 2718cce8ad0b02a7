// The pseudo-inverse family (paper eqs. 37–38, and redistribution). Heuristics: they meet the
// demand exactly when no bound is active, and always return commands within the bounds.
#pragma once

#include <cstdint>
#include <type_traits>

#include "ftalloc/allocators.h"
#include "ftalloc/allocator.h"
#include "cold.h"
#include "factored_pseudo_inverse.h"

namespace ftalloc {

// u = u_p + B⁺(τ − B u_p), B⁺ of eq. 37 by `method` (FactoredPseudoInverse) with W by `weights`,
// then shortened uniformly into the box from clamp(u_p) (keeps τ_achieved's direction).
// Float: factorization and solve in float, residual, box and status in double (docs/float32.md).
// A rank loss sets Solution::rank and, for the methods that name them, the dropped axes.
// Registered as "pseudo-inverse" (kEigenMatrix, kUnit), "weighted-pseudo-inverse" (kEigenMatrix,
// kFault), "<method>-pseudo-inverse" (kFault, cached only for kPrecomputed), their "-f32" twins,
// and "pseudo-inverse-f32" (float, kPrecomputed, kUnit).
template <typename Scalar>
class BasicPseudoInverseAllocator final : public Allocator {
 public:
  FTALLOC_COLD BasicPseudoInverseAllocator(PseudoInverseMethod method, PseudoInverseWeights weights,
                                           PseudoInverseCaching caching, PseudoInverseOptions options = {});
  // The method fixed where it is built (kMethod<M>): a program links that factorization alone.
  template <PseudoInverseMethod M>
  FTALLOC_COLD BasicPseudoInverseAllocator(std::integral_constant<PseudoInverseMethod, M> method,
                                           PseudoInverseWeights weights, PseudoInverseCaching caching,
                                           PseudoInverseOptions options = {})
      : weights_(weights), caching_(caching), options_(options), pseudo_inverse_(method, options.rank_tolerance) {}
  FTALLOC_COLD ~BasicPseudoInverseAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

  const FactoredPseudoInverse<Scalar>& pseudo_inverse() const { return pseudo_inverse_; }

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  // The inverse weights B⁺ is factored with: the problem's (kFault) or unit_inverse_weight_.
  const Eigen::VectorXd& InverseWeight(const EffectiveProblem& problem);

  PseudoInverseWeights weights_;
  PseudoInverseCaching caching_;
  PseudoInverseOptions options_;
  FactoredPseudoInverse<Scalar> pseudo_inverse_;
  std::uint64_t factored_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd unit_inverse_weight_;  // n, kUnit: 1 for free actuators, 0 for removed
  Eigen::VectorXd residual_;             // m
};
using PseudoInverseAllocator = BasicPseudoInverseAllocator<double>;
extern template class BasicPseudoInverseAllocator<double>;
extern template class BasicPseudoInverseAllocator<float>;

// The fault-weighted B⁺ the clipped and redistributed allocators apply: double kEigenMatrix
// (the n×m matrix by GEMV), float kEigen (docs/float32.md, 'The pseudo-inverses in float').
template <typename Scalar>
constexpr PseudoInverseMethod kFaultWeightedMethod =
    std::is_same_v<Scalar, float> ? PseudoInverseMethod::kEigen : PseudoInverseMethod::kEigenMatrix;

// The paper's clipped pseudo-inverse (eq. 38): u = sat(u_p + B⁺(τ − B u_p)) with the
// fault-weighted B⁺ of eq. 37 (kFaultWeightedMethod), each actuator clipped to its own bounds.
// Scalar = float ("clipped-pseudo-inverse-f32"): B⁺ factored and applied in float on the
// normalised system; the residual τ − B u_p, the clip and the status in double,
// exact at 1024 ε_f = 1.2e-4 of the force scale (DemandTolerance).
template <typename Scalar>
class BasicClippedPseudoInverseAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit BasicClippedPseudoInverseAllocator(PseudoInverseOptions options = {});
  FTALLOC_COLD ~BasicClippedPseudoInverseAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  PseudoInverseOptions options_;
  FactoredPseudoInverse<Scalar> pseudo_inverse_;
  std::uint64_t pseudo_inverse_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd residual_;  // m
};
using ClippedPseudoInverseAllocator = BasicClippedPseudoInverseAllocator<double>;
extern template class BasicClippedPseudoInverseAllocator<double>;
extern template class BasicClippedPseudoInverseAllocator<float>;

// Redistributed pseudo-inverse: allocate with the fault-weighted B⁺, fix every actuator that
// leaves its bounds at the bound it crossed (a zero inverse weight), re-allocate τ − B u_fixed
// over the others, and repeat until none saturates or none is free; iterations = passes.
// Float: each pass's B⁺ in float (LaterPassPseudoInverse), residuals, saturation test, fixing and
// status in double, exact at 1024 ε_f.
template <typename Scalar>
class BasicRedistributedPseudoInverseAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit BasicRedistributedPseudoInverseAllocator(RedistributedPseudoInverseOptions options = {});
  FTALLOC_COLD ~BasicRedistributedPseudoInverseAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  RedistributedPseudoInverseOptions options_;
  FactoredPseudoInverse<Scalar> first_pass_;  // cached across cycles: the unreduced B⁺
  std::uint64_t first_pass_id_ = 0;            // EffectiveProblem::actuators_id of first_pass_'s input
  FactoredPseudoInverse<Scalar> later_pass_;   // for each reduced actuator set (float: kCod)
  Eigen::VectorXd pass_inverse_weight_;  // n: 0 for fixed actuators
  Eigen::VectorXd residual_;             // m
};
using RedistributedPseudoInverseAllocator = BasicRedistributedPseudoInverseAllocator<double>;
extern template class BasicRedistributedPseudoInverseAllocator<double>;
extern template class BasicRedistributedPseudoInverseAllocator<float>;

}  // namespace ftalloc
