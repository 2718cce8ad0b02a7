#include "ftalloc/pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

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
  unit_inverse_weight_.resize(problem.actuators());
  residual_.resize(problem.axes());
  for (Eigen::Index j = 0; j < problem.free.size(); ++j) {
    unit_inverse_weight_[j] = problem.free[j] ? 1.0 : 0.0;  // W = I over the free actuators
  }
  pseudo_inverse_.Update(problem.B, unit_inverse_weight_);
  internal::PseudoInverseStep(problem, pseudo_inverse_.matrix(), problem.preferred, residual_,
                              solution->u);
  const double alpha = internal::ShortenIntoBox(problem, solution->u);
  if (alpha < 1.0) solution->SetMessage("step shortened to %.4g of the pseudo-inverse's", alpha);
  solution->iterations = 1;
  return internal::PseudoInverseStatus(problem, solution->u, options_.demand_tolerance,
                                       pseudo_inverse_.rank(), solution);
}

}  // namespace ftalloc
