#include "ftalloc/pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

ClippedPseudoInverseAllocator::ClippedPseudoInverseAllocator(PseudoInverseOptions options)
    : options_(options), pseudo_inverse_(options.rank_tolerance) {}

std::string_view ClippedPseudoInverseAllocator::summary() const noexcept {
  return "fault-weighted pseudo-inverse, each actuator clipped to its bounds (eq. 38)";
}

AllocatorTraits ClippedPseudoInverseAllocator::traits() const noexcept {
  return {ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true};
}

Status ClippedPseudoInverseAllocator::DoAllocate(const EffectiveProblem& problem,
                                                 Solution* solution) {
  residual_.resize(problem.axes());
  // eq. 37, cached: B and W⁻¹ are those of the last call when the actuators' id is.
  if (problem.actuators_id == 0 || problem.actuators_id != pseudo_inverse_id_) {
    pseudo_inverse_.Update(problem.B, problem.inverse_weight);
    pseudo_inverse_id_ = problem.actuators_id;
  }
  internal::PseudoInverseStep(problem, pseudo_inverse_.matrix(), problem.preferred, residual_,
                              solution->u);
  const int clipped = internal::ClampIntoBox(problem, solution->u);  // eq. 38
  if (clipped > 0) {  // "%d actuator(s) clipped", printf-free (status.h)
    solution->ClearMessage();
    solution->AppendInteger(clipped);
    solution->AppendText(" actuator(s) clipped");
  }
  solution->iterations = 1;
  return internal::PseudoInverseStatus(problem, solution->u, options_.demand_tolerance,
                                       pseudo_inverse_.rank(), solution);
}

}  // namespace ftalloc
