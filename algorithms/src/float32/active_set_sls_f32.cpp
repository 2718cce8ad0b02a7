// "active-set-min-norm-f32", "warm-active-set-min-norm-f32", "active-set-sls-f32": MIN-NORM /
// SLS by BasicSlsSolver<float> on the problem FloatBoundary normalises (u = s_u u',
// B = s_B B', τ = s_B s_u τ', d' = d/d_max).
#include "active_set.h"
#include "float_warm_start.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

template <>
Status BasicActiveSetSlsAllocator<float>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  // MIN-NORM's D = W = W_u²·diag(w) (eq. 32): d = ω/w_u², the inverse weight of eq. 37.
  if (!boundary_.Load(problem.B, problem.tau, problem.lower, problem.upper, problem.preferred,
                      problem.inverse_weight, nullptr, problem.demand_weight, solution)) {
    solution->u = problem.preferred.cwiseMax(problem.lower).cwiseMin(problem.upper);
    return Status::kNumericalFailure;  // beyond float; warm-start state untouched
  }
  // Stage 1 resumes only the same problem again: on a new demand float's unresolved multipliers
  // can leave an attainable vertex demand best-effort.
  const bool resume = internal::ResumeOnlyTheSameProblem(repeated_, problem, warm_start_ == WarmStart::kWarm && has_start_,
                                                         u_, state_);
  boundary_.ToScaled(u_, scaled_u_);
  const Status status = solver_.Solve(boundary_.B(), boundary_.tau(), boundary_.lower(), boundary_.upper(),
                                      boundary_.preferred(), boundary_.d(), boundary_.demand_weight(),
                                      boundary_.force_scale(), scaled_u_, state_, &solution->iterations, resume);
  boundary_.FromScaled(scaled_u_, problem.lower, problem.upper, solution->u);  // inside the double box
  // The next warm start resumes stage 1 where it ended.
  boundary_.FromScaled(solver_.stage_one_u(), problem.lower, problem.upper, u_);
  state_ = solver_.stage_one_state();
  if (status == Status::kNumericalFailure) {
    has_start_ = false;
    solution->SetMessage("the Schur complement could not be decomposed (float32)");
    return status;
  }
  has_start_ = true;
  // Back to the stated problem's multipliers, undoing SlsSolver's own D normalisation too.
  boundary_.Multipliers(solver_.demand_multiplier(), solver_.bound_multiplier(), solver_.multiplier_scale(),
                        demand_multiplier_, bound_multiplier_);
  internal::CopyMultipliers(demand_multiplier_, bound_multiplier_, problem.inverse_weight, problem, solution);
  return internal::SlsAnswerStatus(problem, status, solver_.used_exact_stage(), options_.demand_tolerance, solution);
}

}  // namespace ftalloc
