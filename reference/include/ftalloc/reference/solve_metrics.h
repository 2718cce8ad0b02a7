// What one solve is judged by: how far the achieved τ misses the demand and whether the
// commands stay in their fault-adjusted bounds. Shared by campaigns, margins and recommend.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/problem.h"

namespace ftalloc::reference {

// ‖W_v(τ_achieved − τ)‖₂ in the units of τ (W_v = I when the problem has no demand weights).
inline double AllocationError(const Problem& problem, const Eigen::VectorXd& tau_achieved) {
  if (problem.demand_weight.size() == 0) return (tau_achieved - problem.tau).norm();
  return problem.demand_weight.cwiseProduct(tau_achieved - problem.tau).norm();
}

// ‖W_v τ‖₂, the scale AllocationError is divided by for a relative error.
inline double DemandNorm(const Problem& problem) {
  if (problem.demand_weight.size() == 0) return problem.tau.norm();
  return problem.demand_weight.cwiseProduct(problem.tau).norm();
}

// The excess recommend ranks by: how much more than `least` (the least attainable miss, in the
// units of AllocationError) the answer misses, relative to the demand's scale max(‖W_v τ‖₂, 1e-300).
// `faulted` was built from the problem with this τ.
inline double RelativeExcess(const Problem& problem, const EffectiveProblem& /*faulted*/,
                             const Eigen::VectorXd& tau_achieved, double least) {
  const double excess = std::max(0.0, AllocationError(problem, tau_achieved) - least);
  return excess / std::max(DemandNorm(problem), 1e-300);
}

// Commands outside the fault-adjusted bounds (no tolerance), or a removed actuator (failed or
// stuck) not at the command allocate() must write for it. `faulted` was built from the problem.
inline int CountBoundViolations(const EffectiveProblemBuilder& faulted, const Eigen::VectorXd& u) {
  const EffectiveProblem& e = faulted.effective();
  int violations = 0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (e.free[j]) {
      violations += (u[j] < e.lower[j] || u[j] > e.upper[j]) ? 1 : 0;
    } else {
      violations += u[j] != faulted.removed_command()[j] ? 1 : 0;
    }
  }
  return violations;
}

}  // namespace ftalloc::reference
