// What one solve is judged by: how far the achieved τ misses the demand and whether the
// commands stay in their fault-adjusted bounds. Shared by campaigns, margins and recommend.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/problem.h"

namespace ftalloc::reference {

// ‖W_v(τ_achieved − τ)‖₂ in the units of τ (W_v = I when the problem has no demand weights);
// stableNorm: a miss of 1e308 is not squared into infinity.
inline double AllocationError(const Problem& problem, const Eigen::VectorXd& tau_achieved) {
  if (problem.demand_weight.size() == 0) return (tau_achieved - problem.tau).stableNorm();
  return problem.demand_weight.cwiseProduct(tau_achieved - problem.tau).stableNorm();
}

// The scale a miss is judged on: ‖W_v s‖₂ with s_i = |τ_i| + the faulted box's reach on axis i
// (EffectiveProblem::axis_force_scale), so ≥ max(‖W_v τ‖₂, ‖W_v reach‖₂): it vanishes only for
// τ = 0 on a vehicle that can produce no force. `faulted` was built or updated for this τ.
inline double MissScale(const EffectiveProblem& faulted) {
  return faulted.demand_weight.cwiseProduct(faulted.axis_force_scale).stableNorm();
}

// What recommend and compare rank by: how much more than `least` (the least attainable miss,
// in AllocationError's units; 0 for the plain miss) the answer misses, ÷ MissScale. In [0, 2]
// for a command in its bounds (|(B u)_i| ≤ reach_i); 0 when there is no miss at all.
inline double RelativeExcess(const Problem& problem, const EffectiveProblem& faulted,
                             const Eigen::VectorXd& tau_achieved, double least) {
  const double excess = std::max(0.0, AllocationError(problem, tau_achieved) - least);
  return excess == 0.0 ? 0.0 : excess / MissScale(faulted);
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
