#include "ftalloc/pseudo_inverse_qp_f32.h"

#include <cmath>
#include <limits>

#include "pseudo_inverse_steps.h"

namespace ftalloc {

PseudoInverseQpF32Allocator::PseudoInverseQpF32Allocator(ActiveSetSlsOptions options)
    : options_(options),
      pseudo_inverse_(PseudoInverseMethod::kEigen, std::sqrt(PseudoInverseOptions{}.rank_tolerance)),
      correction_solver_(options.sls) {}

std::string_view PseudoInverseQpF32Allocator::summary() const noexcept {
  return "float32 paper's method: fault-weighted pseudo-inverse, clip, then the QP correction M (eqs. 39-42)";
}

AllocatorTraits PseudoInverseQpF32Allocator::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         options_.demand_tolerance};
  traits.epsilon = static_cast<double>(std::numeric_limits<float>::epsilon());
  return traits;
}

Status PseudoInverseQpF32Allocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  residual_.resize(m);
  correction_solver_.Resize(m, n);
  for (Eigen::VectorXd* v : {&step_, &saturated_, &correction_lower_, &correction_upper_, &correction_preferred_,
                             &correction_command_}) {
    v->resize(n);  // sized on every path, so a first correction later does not allocate
  }
  correction_tau_.resize(m);
  state_.resize(n);
  boundary_.Reserve(m, n);
  scaled_command_.resize(n);
  pseudo_inverse_.Reserve(m, n);
  pseudo_inverse_.Factor(problem.B, problem.inverse_weight);  // eq. 37, in float
  residual_ = problem.tau;
  residual_.noalias() -= problem.B * problem.preferred;
  pseudo_inverse_.Apply(residual_, step_);
  saturated_ = problem.preferred + step_;                            // T
  const int clipped = internal::ClampIntoBox(problem, saturated_);  // T_sat, eq. 38
  solution->iterations = 0;
  if (clipped == 0 && DemandMet(problem, saturated_, options_.demand_tolerance)) {
    solution->u = saturated_;  // T meets τ inside the box: no correction needed
    return Status::kExact;
  }
  // Correction problem (eqs. 39–42) in M: bounds shifted by T_sat, preferred M = 0.
  internal::SetUpCorrection(problem, saturated_, correction_tau_, correction_lower_, correction_upper_,
                            correction_preferred_, correction_command_);
  if (!boundary_.Load(problem.B, correction_tau_, correction_lower_, correction_upper_, correction_preferred_,
                      problem.inverse_weight, nullptr, problem.demand_weight, solution)) {
    solution->u = saturated_;  // beyond float: T_sat, inside the box
    return Status::kNumericalFailure;
  }
  boundary_.ToScaled(correction_command_, scaled_command_);
  state_.setConstant(n, BoundState::kFree);
  const Status status = correction_solver_.Solve(boundary_.B(), boundary_.tau(), boundary_.lower(), boundary_.upper(),
                                                 boundary_.preferred(), boundary_.d(), boundary_.demand_weight(),
                                                 boundary_.force_scale(), scaled_command_, state_,
                                                 &solution->iterations);
  boundary_.FromScaled(scaled_command_, correction_lower_, correction_upper_, correction_command_);
  return internal::FinishCorrection(problem, status, correction_solver_.used_exact_stage(), clipped, saturated_,
                                    correction_command_, options_.demand_tolerance, "correction QP (float32)",
                                    solution);
}

}  // namespace ftalloc
