// "clipped-pseudo-inverse" and its float32 twin "clipped-pseudo-inverse-f32": eq. 37, then eq. 38.
#include <limits>
#include <type_traits>

#include "demand_met.h"
#include "pseudo_inverse.h"
#include "apply_pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

template <typename Scalar>
BasicClippedPseudoInverseAllocator<Scalar>::BasicClippedPseudoInverseAllocator(PseudoInverseOptions options)
    : options_(options), pseudo_inverse_(kMethod<kFaultWeightedMethod<Scalar>>, options.rank_tolerance) {}

template <typename Scalar>
std::string_view BasicClippedPseudoInverseAllocator<Scalar>::name() const noexcept {
  return std::is_same_v<Scalar, float> ? "clipped-pseudo-inverse-f32" : "clipped-pseudo-inverse";
}

template <typename Scalar>
std::string_view BasicClippedPseudoInverseAllocator<Scalar>::summary() const noexcept {
  return std::is_same_v<Scalar, float>
             ? "float32 fault-weighted pseudo-inverse, each actuator clipped to its bounds (eq. 38)"
             : "fault-weighted pseudo-inverse, each actuator clipped to its bounds (eq. 38)";
}

template <typename Scalar>
AllocatorTraits BasicClippedPseudoInverseAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         DemandTolerance<Scalar>(options_.demand_tolerance)};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return traits;  // condition_power 2: B⁺ from the eigen-decomposition of B W⁻¹ Bᵀ
}

template <typename Scalar>
Status BasicClippedPseudoInverseAllocator<Scalar>::DoAllocate(const EffectiveProblem& problem,
                                                               Solution* solution) {
  residual_.resize(problem.axes());
  // eq. 37, cached: B and W⁻¹ are those of the last call when the actuators' id is.
  if (problem.actuators_id == 0 || problem.actuators_id != pseudo_inverse_id_) {
    pseudo_inverse_id_ = 0;  // until the update has succeeded
    pseudo_inverse_.Reserve(problem.axes(), problem.actuators());
    pseudo_inverse_.Factor(problem.B, problem.inverse_weight);
    pseudo_inverse_id_ = problem.actuators_id;
  }
  // u = u_p + B⁺(τ − B u_p): the residual in double, the step in Scalar.
  internal::DemandResidual(problem, problem.preferred, residual_);
  internal::AddPseudoInverseStep(pseudo_inverse_, problem.preferred, residual_, solution->u);
  const int clipped = internal::ClampIntoBox(problem, solution->u);  // eq. 38
  solution->diagnostics.clipped = clipped;
  solution->iterations = 1;
  return internal::PseudoInverseStatus(problem, solution->u, DemandTolerance<Scalar>(options_.demand_tolerance),
                                       pseudo_inverse_.rank(),
                                       solution);
}

template <typename Scalar>
BasicClippedPseudoInverseAllocator<Scalar>::~BasicClippedPseudoInverseAllocator() = default;

template class BasicClippedPseudoInverseAllocator<double>;
template class BasicClippedPseudoInverseAllocator<float>;

}  // namespace ftalloc
