#include "ftalloc/active_set.h"
#include "ftalloc/pseudo_inverse.h"
#include "pseudo_inverse_steps.h"
#include "product_kernels.h"

#include <cmath>

namespace ftalloc {

PseudoInverseQpAllocator::PseudoInverseQpAllocator(ActiveSetSlsOptions options)
    : options_(options), pseudo_inverse_(PseudoInverseOptions{}.rank_tolerance), correction_solver_(options.sls) {}

std::string_view PseudoInverseQpAllocator::summary() const noexcept {
  return "the paper's method: fault-weighted pseudo-inverse, clip, then a QP correction M (eqs. 39-42)";
}

AllocatorTraits PseudoInverseQpAllocator::traits() const noexcept {
  return {ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true, options_.demand_tolerance};
}

// T inside the box is the answer only if it meets τ to rounding (1e-12 of the terms of B T, the
// active set's inconsistency test), not merely to the demand tolerance: a direction eq. 37 dropped
// or kept weakly (error ε·cond(B)²) can leave a miss just below it. Eqs. 39–42 then close the rest;
// on the vehicles' well-conditioned B no correction runs.
bool PseudoInverseQpAllocator::MeetsToRounding(const EffectiveProblem& problem, const Eigen::VectorXd& u) {
  const Eigen::Index m = problem.axes();
  double terms = problem.tau.lpNorm<Eigen::Infinity>();
  for (Eigen::Index j = 0; j < u.size(); ++j) terms += column_size_[j] * std::abs(u[j]);
  residual_ = problem.tau;
  internal::GemvAccumulate(problem.B.data(), m, u.size(), u.data(), -1.0, residual_.data(), /*finite_matrix=*/true);
  return residual_.lpNorm<Eigen::Infinity>() <= kRoundingTolerance * terms;
}

Status PseudoInverseQpAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  residual_.resize(m);
  correction_solver_.Resize(m, n);
  for (Eigen::VectorXd* v : {&saturated_, &correction_lower_, &correction_upper_, &correction_preferred_,
                             &correction_command_}) {
    v->resize(n);  // sized on every path, so a first correction later does not allocate
  }
  correction_tau_.resize(m);
  state_.resize(n);
  if (pseudo_inverse_.Update(problem.B, problem.inverse_weight) || column_size_.size() != n) {  // eq. 37, cached
    column_size_.resize(n);
    for (int j = 0; j < n; ++j) column_size_[j] = problem.B.col(j).lpNorm<Eigen::Infinity>();  // ‖b_j‖∞
  }
  internal::PseudoInverseStep(problem, pseudo_inverse_.matrix(), problem.preferred, residual_, saturated_);  // T
  const int clipped = internal::ClampIntoBox(problem, saturated_);  // T_sat, eq. 38
  solution->iterations = 0;
  if (clipped == 0 && DemandMet(problem, saturated_, options_.demand_tolerance) && MeetsToRounding(problem, saturated_)) {
    solution->u = saturated_;  // T meets τ inside the box: no correction needed
    return Status::kExact;
  }
  // Correction problem (eqs. 39–42) in M: bounds shifted by T_sat, preferred M = 0.
  internal::SetUpCorrection(problem, saturated_, correction_tau_, correction_lower_, correction_upper_,
                            correction_preferred_, correction_command_);
  state_.setConstant(n, BoundState::kFree);
  const Status status =
      correction_solver_.Solve(problem.B, correction_tau_, correction_lower_, correction_upper_, correction_preferred_,
                        problem.inverse_weight, problem.demand_weight, problem.force_scale, correction_command_, state_,
                        &solution->iterations);
  return internal::FinishCorrection(problem, status, correction_solver_.used_exact_stage(), clipped, saturated_,
                                    correction_command_, options_.demand_tolerance, "correction QP", solution);
}

}  // namespace ftalloc
