#include "ftalloc/allocator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ftalloc/validation.h"
#include "product_kernels.h"
#include "sizing_guard.h"
#include "small_kernels.h"

namespace ftalloc {

std::string_view ToString(ProblemClass problem_class) noexcept {
  switch (problem_class) {
    case ProblemClass::kMinNorm: return "min-norm";
    case ProblemClass::kWls: return "wls";
    case ProblemClass::kSls: return "sls";
    case ProblemClass::kHeuristic: return "heuristic";
  }
  return "unknown";
}

Status Allocator::allocate(const Problem& problem, Solution* solution) noexcept {
  if (solution == nullptr) return Status::kInvalidInput;
  solution->iterations = 0;
  solution->rank = -1;
  // A control loop re-sends the same vehicle with a new τ: then only the demand needs checking
  // and the faulted problem only its demand side (the rest passed validation last time).
  const bool same_actuators = builder_.SameActuators(problem);
  const bool valid = same_actuators ? ValidateDemand(problem, solution) : ValidateProblem(problem, solution);
  if (!valid) {  // the message names the field; state stays untouched
    solution->status = Status::kInvalidInput;
    return solution->status;
  }
  const StepOutcome sized = RunGuarded([&] {
    if (same_actuators) {
      builder_.UpdateDemand(problem);
    } else {
      builder_.Build(problem);
      has_vehicle_ = false;  // the per-cycle interface's vehicle is no longer the one built
    }
    SizeSolution(solution, problem.axes(), problem.actuators());
  });
  if (sized != StepOutcome::kCompleted) {  // only std::bad_alloc can leave these steps
    solution->SetMessage("out of memory while sizing a %d×%d problem", problem.axes(),
                         problem.actuators());
    solution->status = Status::kNumericalFailure;
    return solution->status;
  }
  return Solve(solution);
}

void ResizeSolution(Solution* solution, Eigen::Index axes, Eigen::Index actuators) {
  if (solution->u.size() != actuators) solution->u.setZero(actuators);
  if (solution->tau_achieved.size() != axes) solution->tau_achieved.setZero(axes);
}

Status Allocator::Solve(Solution* solution) noexcept {
  const EffectiveProblem& effective = builder_.effective();
  solution->ClearMessage();
  solution->diagnostics = Diagnostics{};
  solution->unreachable_axes = effective.unreachable_axes;

  Status status = Status::kNumericalFailure;
  // DoAllocate may size its workspace on a first call.
  const StepOutcome solved = RunGuarded([&] { status = DoAllocate(effective, solution); });
  if (solved != StepOutcome::kCompleted) {
    if (solved == StepOutcome::kOutOfMemory) {
      solution->SetMessage("out of memory while sizing %s's workspace", name().data());
    } else {
      solution->SetMessage("%s failed with an exception", name().data());
    }
    status = Status::kNumericalFailure;
    solution->u.setConstant(std::numeric_limits<double>::quiet_NaN());  // replaced below
  }

  const Eigen::Index n = effective.actuators();
  double* u = solution->u.data();
  if (effective.free_count < n) {  // some actuator removed (failed or stuck): write its command
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!effective.free[j]) u[j] = builder_.removed_command()[j];
    }
  }
  solution->diagnostics.rate_pinned = effective.rate_pinned_count;
  solution->diagnostics.first_rate_pinned = effective.first_rate_pinned;
  if (!internal::AllFinite(solution->u)) {
    // Never hand out NaN: fall back to u_p clamped into the faulted box, and say so.
    for (Eigen::Index j = 0; j < effective.free.size(); ++j) {
      solution->u[j] = effective.free[j] ? std::clamp(effective.preferred[j], effective.lower[j], effective.upper[j])
                                         : builder_.removed_command()[j];
    }
    solution->SetMessage("%s produced a non-finite command; u is u_p clamped into the bounds", name().data());
    status = Status::kNumericalFailure;
  }
  // = model_B·u, bit for bit (model B: the validated B times f ∈ [0, 1], finite)
  internal::Gemv(builder_.model_B(), solution->u, solution->tau_achieved, /*finite_matrix=*/true);
  solution->status = status;
  return status;
}

}  // namespace ftalloc
