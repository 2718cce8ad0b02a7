#include "active_set.h"
#include "pseudo_inverse_steps.h"

#include <cmath>
#include <limits>
#include <type_traits>

namespace ftalloc {
template <typename Scalar>
BasicActiveSetWlsAllocator<Scalar>::BasicActiveSetWlsAllocator(WarmStart warm_start, ActiveSetWlsOptions options)
    : warm_start_(warm_start), options_(options), solver_(options.active_set) {}

template <typename Scalar>
BasicActiveSetWlsAllocator<Scalar>::~BasicActiveSetWlsAllocator() = default;

template <typename Scalar>
std::string_view BasicActiveSetWlsAllocator<Scalar>::name() const noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    return warm_start_ == WarmStart::kWarm ? "warm-active-set-wls-f32" : "active-set-wls-f32";
  }
  return warm_start_ == WarmStart::kWarm ? "warm-active-set-wls" : "active-set-wls";
}

template <typename Scalar>
std::string_view BasicActiveSetWlsAllocator<Scalar>::summary() const noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    return warm_start_ == WarmStart::kWarm ? "float32 WLS by primal active set, warm-started"
                                           : "float32 WLS by primal active set (normalised, converted at the boundary)";
  }
  return warm_start_ == WarmStart::kWarm
             ? "WLS by primal active set, warm-started from the previous cycle's working set and factor"
             : "WLS (Haerkegaard) by primal active set on the m x m Schur complement, cold start";
}

template <typename Scalar>
AllocatorTraits BasicActiveSetWlsAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kWls, warm_start_ == WarmStart::kWarm, /*allocation_free=*/true,
                         options_.demand_tolerance};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return traits;
}

template <>
Status BasicActiveSetWlsAllocator<double>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  representable_tau_.resize(m);  // no-op unless m changes: the retry below does not allocate
  weights_.Update(problem);  // d = W⁻¹, c = 1/(γ W_v²), unless the problem's are unchanged
  const bool resume = warm_start_ == WarmStart::kWarm && has_start_ && u_.size() == n;
  if (!resume) {
    u_ = problem.preferred;
    state_.setConstant(n, BoundState::kFree);
  }
  // A demand whose WLS terms overflow (τ = 1e308) fails the solve: it is solved again, cold, on
  // it clamped; the next call clamps first (a warm re-solve of it resumes), until one needs none.
  int clamped_axis = demand_clamped_ ? internal::ClampUnrepresentableDemand(problem, representable_tau_) : -1;
  Status status = solver_.Solve(problem.B, clamped_axis >= 0 ? representable_tau_ : problem.tau, problem.lower,
                                problem.upper, problem.preferred, weights_.d(), weights_.c(), u_, state_,
                                &solution->iterations, problem.actuators_id);
  if (status == Status::kNumericalFailure && clamped_axis < 0) {
    clamped_axis = internal::ClampUnrepresentableDemand(problem, representable_tau_);
    if (clamped_axis >= 0) {
      solver_.ForgetFactor();
      u_ = problem.preferred;
      state_.setConstant(n, BoundState::kFree);
          status = solver_.Solve(problem.B, representable_tau_, problem.lower, problem.upper, problem.preferred,
                             weights_.d(), weights_.c(), u_, state_, &solution->iterations, problem.actuators_id);
    }
  }
  demand_clamped_ = clamped_axis >= 0;
  if (status == Status::kNumericalFailure) {
    has_start_ = false;  // do not resume from a broken iterate
    solver_.ForgetFactor();
    solution->SetMessage("the Schur complement could not be factored");
    solution->u = u_;
    return status;
  }
  has_start_ = true;
  solution->u = u_;
  if (solver_.polish_changes() >= 0) {  // a warm start resumes from the WLS method's own answer
    u_ = solver_.unpolished_u();
    state_ = solver_.unpolished_state();
  }
  internal::CopyMultipliers(solver_.demand_multiplier(), solver_.bound_multiplier(), weights_.d(), problem, solution);
  if (status == Status::kMaxIterations) {
    solution->SetMessage("stopped after %d working-set changes", solution->iterations);
    return status;
  }
  solution->diagnostics.effort_polish_changes = solver_.polish_changes();  // −1: no polish kept
  if (clamped_axis >= 0) {
    solution->diagnostics.clamped_demand_axis = clamped_axis;
    solution->diagnostics.clamped_demand = representable_tau_[clamped_axis];
    return DemandMet(problem, solution->u, options_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
  }
  // The solver's τ − Bu at this u (kExact), not B·u formed again.
  return DemandMissMet(problem, solver_.demand_residual().data(), options_.demand_tolerance) ? Status::kExact
                                                                                                : Status::kBestEffort;
}

template class BasicActiveSetWlsAllocator<double>;
template class BasicActiveSetWlsAllocator<float>;

}  // namespace ftalloc
