// Whether a command meets the demand: the one definition behind every allocator's kExact.
#pragma once

#include <Eigen/Core>

#include "ftalloc/problem.h"

namespace ftalloc {

// max_i w_v,i·|(B u − τ)_i| ≤ tolerance · force_scale · max_i w_v,i, with force_scale the
// magnitude of what the faulted box can reach (EffectiveProblem::force_scale): scale-aware.
bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance);
// The same test of a miss already formed: `miss` (m entries) is B u − τ or τ − B u.
bool DemandMissMet(const EffectiveProblem& problem, const double* miss, double tolerance);

}  // namespace ftalloc
