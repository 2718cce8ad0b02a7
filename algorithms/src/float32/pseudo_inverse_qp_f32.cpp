// "pseudo-inverse-qp-f32"'s correction (eqs. 39–42): normalised and solved in float through
// FloatBoundary, clamped into its double box.
#include "pseudo_inverse_qp.h"

#include "pseudo_inverse_steps.h"

namespace ftalloc {

template <>
Status BasicPseudoInverseQpAllocator<float>::SolveCorrection(const EffectiveProblem& problem, int clipped,
                                                             Solution* solution) {
  if (!boundary_.Load(problem.B, correction_tau_, correction_lower_, correction_upper_, correction_preferred_,
                      problem.inverse_weight, nullptr, problem.demand_weight, solution)) {
    solution->u = saturated_;  // beyond float: T_sat, inside the box
    return Status::kNumericalFailure;
  }
  boundary_.ToScaled(correction_command_, scaled_command_);
  state_.setConstant(problem.actuators(), BoundState::kFree);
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
