#include "ftalloc/pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

#include <limits>

namespace ftalloc {

PseudoInverseAllocator::PseudoInverseAllocator(PseudoInverseOptions options)
    : options_(options), pseudo_inverse_(options.rank_tolerance) {}

std::string_view PseudoInverseAllocator::summary() const noexcept {
  return "plain Moore-Penrose pseudo-inverse, no fault weights; step shortened into the box";
}

AllocatorTraits PseudoInverseAllocator::traits() const noexcept {
  return {ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true};
}

Status PseudoInverseAllocator::DoAllocate(const EffectiveProblem& problem,
                                          Solution* solution) {
  residual_.resize(problem.axes());
  // B and the free set are those of the last call when the actuators' id is: B⁺ is current.
  if (problem.actuators_id == 0 || problem.actuators_id != pseudo_inverse_id_) {
    unit_inverse_weight_.resize(problem.actuators());
    for (Eigen::Index j = 0; j < problem.free.size(); ++j) {
      unit_inverse_weight_[j] = problem.free[j] ? 1.0 : 0.0;  // W = I over the free actuators
    }
    pseudo_inverse_.Update(problem.B, unit_inverse_weight_);
    pseudo_inverse_id_ = problem.actuators_id;
  }
  internal::PseudoInverseStep(problem, pseudo_inverse_.matrix(), problem.preferred, residual_,
                              solution->u);
  // B⁺τ from the eigen-decomposition of B W⁻¹ Bᵀ is accurate to ε·κ² (error_growth()).
  const double alpha = internal::ShortenIntoBox(
      problem, solution->u,
      internal::ShorteningRounding(std::numeric_limits<double>::epsilon(), pseudo_inverse_.error_growth()));
  if (alpha < 1.0) internal::SetShortenedMessage(alpha, solution);
  solution->iterations = 1;
  return internal::PseudoInverseStatus(problem, solution->u, options_.demand_tolerance,
                                       pseudo_inverse_.rank(), solution);
}

}  // namespace ftalloc
