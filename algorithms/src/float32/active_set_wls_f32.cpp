// "active-set-wls-f32", "warm-active-set-wls-f32": Härkegård's WLS by BasicBoxActiveSet<float>
// on the problem FloatBoundary normalises (u = s_u u', B = s_B B', c' = c/(s_B² d_max)).
#include "active_set.h"
#include "float_warm_start.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

template <>
Status BasicActiveSetWlsAllocator<float>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int m = problem.axes(), n = problem.actuators();
  solver_.Resize(m, n);
  weights_.Update(problem);  // as in double: d = W⁻¹, c = 1/(γ W_v²)
  if (!boundary_.Load(problem.B, problem.tau, problem.lower, problem.upper, problem.preferred, weights_.d(),
                      &weights_.c(), problem.demand_weight, solution)) {
    // Beyond float: u_p clamped into the box, warm-start state untouched.
    solution->u = problem.preferred.cwiseMax(problem.lower).cwiseMin(problem.upper);
    return Status::kNumericalFailure;
  }
  // Float leaves the effort split unresolved below Γ ε_f‖τ‖: resumed on a changed problem the
  // answer would depend on where the iteration starts.
  internal::ResumeOnlyTheSameProblem(repeated_, problem, warm_start_ == WarmStart::kWarm && has_start_, u_, state_);
  boundary_.ToScaled(u_, scaled_u_);
  const Status status = solver_.Solve(boundary_.B(), boundary_.tau(), boundary_.lower(), boundary_.upper(),
                                      boundary_.preferred(), boundary_.d(), boundary_.c(), scaled_u_, state_,
                                      &solution->iterations);
  if (status == Status::kNumericalFailure) {
    has_start_ = false;  // do not resume from a broken iterate
    solver_.ForgetFactor();
    solution->SetMessage("the Schur complement could not be factored (float32)");
    boundary_.FromScaled(scaled_u_, problem.lower, problem.upper, solution->u);
    return status;
  }
  has_start_ = true;
  boundary_.FromScaled(scaled_u_, problem.lower, problem.upper, u_);  // inside the double box
  solution->u = u_;
  if (solver_.polish_changes() >= 0) {  // a warm start resumes from the WLS method's own answer
    boundary_.FromScaled(solver_.unpolished_u(), problem.lower, problem.upper, u_);
    state_ = solver_.unpolished_state();
  }
  boundary_.Multipliers(solver_.demand_multiplier(), solver_.bound_multiplier(), 1.0, demand_multiplier_,
                        bound_multiplier_);
  internal::CopyMultipliers(demand_multiplier_, bound_multiplier_, weights_.d(), problem, solution);
  if (status == Status::kMaxIterations) {
    solution->SetMessage("stopped after %d working-set changes", solution->iterations);
    return status;
  }
  solution->diagnostics.effort_polish_changes = solver_.polish_changes();  // −1: no polish kept
  return DemandMet(problem, solution->u, options_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
}

}  // namespace ftalloc
