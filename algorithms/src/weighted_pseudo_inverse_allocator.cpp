#include "ftalloc/pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

WeightedPseudoInverseAllocator::WeightedPseudoInverseAllocator(PseudoInverseOptions options)
    : options_(options), pseudo_inverse_(options.rank_tolerance) {}

std::string_view WeightedPseudoInverseAllocator::summary() const noexcept {
  return "fault-weighted pseudo-inverse (eq. 37); step shortened into the box";
}

AllocatorTraits WeightedPseudoInverseAllocator::traits() const noexcept {
  return {ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true};
}

Status WeightedPseudoInverseAllocator::DoAllocate(const EffectiveProblem& problem,
                                                  Solution* solution) {
  residual_.resize(problem.axes());
  pseudo_inverse_.Update(problem.B, problem.inverse_weight);  // eq. 37, cached
  internal::PseudoInverseStep(problem, pseudo_inverse_.matrix(), problem.preferred, residual_,
                              solution->u);
  const double alpha = internal::ShortenIntoBox(problem, solution->u);
  if (alpha < 1.0) solution->SetMessage("step shortened to %.4g of the pseudo-inverse's", alpha);
  solution->iterations = 1;
  return internal::PseudoInverseStatus(problem, solution->u, options_.demand_tolerance,
                                       pseudo_inverse_.rank(), solution);
}

}  // namespace ftalloc
