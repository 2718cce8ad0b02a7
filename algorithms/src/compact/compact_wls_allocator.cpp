#include "compact_wls_allocator.h"

#include <limits>

#include "demand_met.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {
namespace {

template <typename Scalar>
typename BasicCompactWlsSolver<Scalar>::Options SolverOptions(const CompactWlsOptions& options) {
  return {options.max_iterations, static_cast<Scalar>(options.multiplier_tolerance),
          static_cast<Scalar>(options.bound_tolerance), static_cast<Scalar>(options.zero_step_tolerance),
          static_cast<Scalar>(options.rank_tolerance)};
}

}  // namespace

template <typename Scalar>
BasicCompactWlsAllocator<Scalar>::BasicCompactWlsAllocator(CompactWlsOptions options)
    : options_(options), solver_(SolverOptions<Scalar>(options)) {}

template <typename Scalar>
BasicCompactWlsAllocator<Scalar>::~BasicCompactWlsAllocator() = default;

template <typename Scalar>
std::string_view BasicCompactWlsAllocator<Scalar>::name() const noexcept {
  return std::is_same_v<Scalar, float> ? "compact-wls-f32" : "compact-wls";
}

template <typename Scalar>
std::string_view BasicCompactWlsAllocator<Scalar>::summary() const noexcept {
  return std::is_same_v<Scalar, float>
             ? "float32 WLS by a plain primal active set on QR factors: small code, for flash-limited targets"
             : "WLS (Haerkegaard) by a plain primal active set on QR factors: small code, cold start";
}

template <typename Scalar>
AllocatorTraits BasicCompactWlsAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kWls, /*warm_start=*/false, /*allocation_free=*/true,
                         options_.demand_tolerance};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  traits.condition_power = 1;  // orthogonal factorizations only: no normal equations are formed
  return traits;
}

template <typename Scalar>
Status BasicCompactWlsAllocator<Scalar>::Finish(const EffectiveProblem& problem, Status solved,
                                                const AxisVector& lambda, const Eigen::VectorXd& g,
                                                Solution* solution) {
  if (solved == Status::kNumericalFailure) {
    solution->SetMessage(std::is_same_v<Scalar, float> ? "a working set's solution is not finite (float32)"
                                                       : "a working set's solution is not finite");
    return solved;
  }
  internal::CopyMultipliers(lambda, g, weights_.d(), problem, solution);
  if (solved == Status::kMaxIterations) {
    solution->SetMessage("stopped after %d working-set changes", solution->iterations);
    return solved;
  }
  return DemandMet(problem, solution->u, options_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
}

template <>
Status BasicCompactWlsAllocator<double>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  u_.resize(n);
  representable_tau_.resize(m);
  weights_.Update(problem);  // d = W⁻¹, c = 1/(γ W_v²), unless the problem's are unchanged
  Status status = solver_.Solve({problem.B, problem.tau, problem.lower, problem.upper, problem.preferred,
                                 weights_.d(), weights_.c()},
                                u_, &solution->iterations);
  // A demand whose WLS terms overflow (τ = 1e308) is solved again on it clamped.
  const int clamped_axis = status == Status::kNumericalFailure
                               ? internal::ClampUnrepresentableDemand(problem, representable_tau_)
                               : -1;
  if (clamped_axis >= 0) {
    status = solver_.Solve({problem.B, representable_tau_, problem.lower, problem.upper, problem.preferred,
                            weights_.d(), weights_.c()},
                           u_, &solution->iterations);
    if (status != Status::kNumericalFailure) {
      solution->diagnostics.clamped_demand_axis = clamped_axis;
      solution->diagnostics.clamped_demand = representable_tau_[clamped_axis];
    }
  }
  solution->u = u_;
  return Finish(problem, status, solver_.demand_multiplier(), solver_.bound_multiplier(), solution);
}

template <>
Status BasicCompactWlsAllocator<float>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  u_.resize(n);
  weights_.Update(problem);  // as in double: d = W⁻¹, c = 1/(γ W_v²)
  if (!boundary_.Load(problem.B, problem.tau, problem.lower, problem.upper, problem.preferred, weights_.d(),
                      &weights_.c(), problem.demand_weight, solution)) {
    solution->u = problem.preferred.cwiseMax(problem.lower).cwiseMin(problem.upper);
    return Status::kNumericalFailure;
  }
  const Status status = solver_.Solve({boundary_.B(), boundary_.tau(), boundary_.lower(), boundary_.upper(),
                                       boundary_.preferred(), boundary_.d(), boundary_.c()},
                                      u_, &solution->iterations);
  boundary_.FromScaled(u_, problem.lower, problem.upper, solution->u);  // inside the double box
  boundary_.Multipliers(solver_.demand_multiplier(), solver_.bound_multiplier(), 1.0, demand_multiplier_,
                        bound_multiplier_);
  return Finish(problem, status, demand_multiplier_, bound_multiplier_, solution);
}

template class BasicCompactWlsAllocator<double>;
template class BasicCompactWlsAllocator<float>;

}  // namespace ftalloc
