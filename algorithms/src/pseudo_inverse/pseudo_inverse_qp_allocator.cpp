// BasicPseudoInverseQpAllocator: eq. 37, eq. 38, then the correction QP (eqs. 39–42). The float
// correction's boundary is in float32/pseudo_inverse_qp_f32.cpp.
#include "pseudo_inverse_qp.h"

#include <cmath>
#include <limits>
#include <type_traits>

#include "apply_pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

template <typename Scalar>
BasicPseudoInverseQpAllocator<Scalar>::BasicPseudoInverseQpAllocator(ActiveSetSlsOptions options)
    : options_(options),
      pseudo_inverse_(kMethod<kFaultWeightedMethod<Scalar>>, PseudoInverseOptions{}.rank_tolerance),
      correction_solver_(options.sls) {}

template <typename Scalar>
std::string_view BasicPseudoInverseQpAllocator<Scalar>::name() const noexcept {
  return std::is_same_v<Scalar, float> ? "pseudo-inverse-qp-f32" : "pseudo-inverse-qp";
}

template <typename Scalar>
std::string_view BasicPseudoInverseQpAllocator<Scalar>::summary() const noexcept {
  return std::is_same_v<Scalar, float>
             ? "float32 paper's method: fault-weighted pseudo-inverse, clip, then the QP correction M (eqs. 39-42)"
             : "the paper's method: fault-weighted pseudo-inverse, clip, then a QP correction M (eqs. 39-42)";
}

template <typename Scalar>
AllocatorTraits BasicPseudoInverseQpAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         options_.demand_tolerance};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return traits;
}

// T inside the box is the answer only if it meets τ to rounding (1e-12 of the terms of B T, the
// active set's inconsistency test), not merely to the demand tolerance: a direction eq. 37 dropped
// or kept weakly (error ε·cond(B)²) can leave a miss just below it. Eqs. 39–42 then close the rest;
// on the vehicles' well-conditioned B no correction runs.
template <typename Scalar>
bool BasicPseudoInverseQpAllocator<Scalar>::MeetsToRounding(const EffectiveProblem& problem, const Eigen::VectorXd& u) {
  if constexpr (std::is_same_v<Scalar, float>) {
    return true;
  } else {
    double terms = problem.tau.lpNorm<Eigen::Infinity>();
    for (Eigen::Index j = 0; j < u.size(); ++j) terms += column_size_[j] * std::abs(u[j]);
    internal::DemandResidual(problem, u, residual_);
    return residual_.lpNorm<Eigen::Infinity>() <= kRoundingTolerance * terms;
  }
}

template <typename Scalar>
Status BasicPseudoInverseQpAllocator<Scalar>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  residual_.resize(m);
  correction_solver_.Resize(m, n);
  for (Eigen::VectorXd* v : {&saturated_, &correction_lower_, &correction_upper_, &correction_preferred_,
                             &correction_command_}) {
    v->resize(n);  // sized on every path, so a first correction later does not allocate
  }
  correction_tau_.resize(m);
  state_.resize(n);
  if constexpr (std::is_same_v<Scalar, float>) {
    boundary_.Reserve(m, n);
    scaled_command_.resize(n);
  }
  const bool factored = pseudo_inverse_.Factor(problem.B, problem.inverse_weight);  // eq. 37 (double: cached)
  if constexpr (std::is_same_v<Scalar, double>) {
    if (factored || column_size_.size() != n) {
      column_size_.resize(n);
      for (int j = 0; j < n; ++j) column_size_[j] = problem.B.col(j).lpNorm<Eigen::Infinity>();  // ‖b_j‖∞
    }
  }
  internal::DemandResidual(problem, problem.preferred, residual_);
  internal::AddPseudoInverseStep(pseudo_inverse_, problem.preferred, residual_, saturated_);  // T
  const int clipped = internal::ClampIntoBox(problem, saturated_);         // T_sat, eq. 38
  solution->iterations = 0;
  if (clipped == 0 && DemandMet(problem, saturated_, options_.demand_tolerance) && MeetsToRounding(problem, saturated_)) {
    solution->u = saturated_;  // T meets τ inside the box: no correction needed
    return Status::kExact;
  }
  // Correction problem (eqs. 39–42) in M: bounds shifted by T_sat, preferred M = 0.
  internal::SetUpCorrection(problem, saturated_, correction_tau_, correction_lower_, correction_upper_,
                            correction_preferred_, correction_command_);
  return SolveCorrection(problem, clipped, solution);
}

template <>
Status BasicPseudoInverseQpAllocator<double>::SolveCorrection(const EffectiveProblem& problem, int clipped,
                                                              Solution* solution) {
  state_.setConstant(problem.actuators(), BoundState::kFree);
  const Status status =
      correction_solver_.Solve(problem.B, correction_tau_, correction_lower_, correction_upper_, correction_preferred_,
                               problem.inverse_weight, problem.demand_weight, problem.force_scale, correction_command_,
                               state_, &solution->iterations);
  return internal::FinishCorrection(problem, status, correction_solver_.used_exact_stage(), clipped, saturated_,
                                    correction_command_, options_.demand_tolerance, "correction QP", solution);
}

template <typename Scalar>
BasicPseudoInverseQpAllocator<Scalar>::~BasicPseudoInverseQpAllocator() = default;

template class BasicPseudoInverseQpAllocator<double>;
template class BasicPseudoInverseQpAllocator<float>;

}  // namespace ftalloc
