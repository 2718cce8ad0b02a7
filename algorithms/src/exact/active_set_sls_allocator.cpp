#include "active_set.h"
#include "pseudo_inverse_steps.h"

#include <limits>
#include <type_traits>

namespace ftalloc {

template <typename Scalar>
BasicActiveSetSlsAllocator<Scalar>::BasicActiveSetSlsAllocator(ProblemClass declared, WarmStart warm_start,
                                                               ActiveSetSlsOptions options)
    : declared_(declared), warm_start_(warm_start), options_(options), solver_(options.sls) {}

template <typename Scalar>
std::string_view BasicActiveSetSlsAllocator<Scalar>::name() const noexcept {
  const bool warm = warm_start_ == WarmStart::kWarm;
  if constexpr (std::is_same_v<Scalar, float>) {
    if (declared_ == ProblemClass::kSls) return warm ? "warm-active-set-sls-f32" : "active-set-sls-f32";
    return warm ? "warm-active-set-min-norm-f32" : "active-set-min-norm-f32";
  }
  if (declared_ == ProblemClass::kSls) return warm ? "warm-active-set-sls" : "active-set-sls";
  return warm ? "warm-active-set-min-norm" : "active-set-min-norm";
}

template <typename Scalar>
std::string_view BasicActiveSetSlsAllocator<Scalar>::summary() const noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    if (declared_ == ProblemClass::kSls) return "float32 SLS: closest attainable tau, then least weighted norm";
    return warm_start_ == WarmStart::kWarm ? "float32 MIN-NORM by primal active set, warm-started; SLS when unattainable"
                                           : "float32 MIN-NORM by primal active set; SLS answer when tau is unattainable";
  }
  if (declared_ == ProblemClass::kSls) {
    return "SLS: closest attainable tau over the box, then least weighted norm (two active-set stages)";
  }
  return warm_start_ == WarmStart::kWarm
             ? "MIN-NORM by primal active set, warm-started; SLS answer when tau is unattainable"
             : "MIN-NORM by primal active set (eqs. 43-49); SLS answer when tau is unattainable";
}

template <typename Scalar>
AllocatorTraits BasicActiveSetSlsAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{declared_, warm_start_ == WarmStart::kWarm, /*allocation_free=*/true,
                         options_.demand_tolerance};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return traits;
}

template <>
Status BasicActiveSetSlsAllocator<double>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  const bool resume = warm_start_ == WarmStart::kWarm && has_start_ && u_.size() == n;
  if (!resume) {
    u_ = problem.preferred;
    state_.setConstant(n, BoundState::kFree);
  }
  // MIN-NORM's D = W = W_u²·diag(w) (eq. 32): d = ω/w_u², the inverse weight of eq. 37.
  Status status = solver_.Solve(problem.B, problem.tau, problem.lower, problem.upper, problem.preferred,
                                problem.inverse_weight, problem.demand_weight, problem.force_scale, u_, state_,
                                &solution->iterations, resume);
  solution->u = u_;
  u_ = solver_.stage_one_u();  // the next warm start resumes stage 1 where it ended
  state_ = solver_.stage_one_state();
  if (status == Status::kNumericalFailure) {
    has_start_ = false;
    solution->SetMessage("the Schur complement could not be decomposed");
    return status;
  }
  has_start_ = true;
  internal::CopyMultipliers(solver_.demand_multiplier(), solver_.bound_multiplier(), problem.inverse_weight, problem,
                            solution);
  solution->demand_multiplier /= solver_.multiplier_scale();  // undo SlsSolver's D normalisation
  solution->bound_multiplier /= solver_.multiplier_scale();
  return internal::SlsAnswerStatus(problem, status, solver_.used_exact_stage(), options_.demand_tolerance, solution);
}

template <typename Scalar>
BasicActiveSetSlsAllocator<Scalar>::~BasicActiveSetSlsAllocator() = default;

template class BasicActiveSetSlsAllocator<double>;
template class BasicActiveSetSlsAllocator<float>;

}  // namespace ftalloc
