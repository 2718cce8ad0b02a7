// Whether a command meets the demand: the one definition behind every allocator's kExact.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "ftalloc/allocators.h"
#include "ftalloc/problem.h"

namespace ftalloc {

// w_v,i·|(B u − τ)_i| ≤ tolerance · axis_force_scale_i · max_k w_v,k for every axis i, with
// axis_force_scale_i = |τ_i| + what the faulted box can reach on axis i
// (EffectiveProblem::axis_force_scale): scale-aware per axis.
bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance);

// The same test of a miss already formed: `miss` (m entries) is B u − τ or τ − B u.
bool DemandMissMet(const EffectiveProblem& problem, const double* miss, double tolerance);

}  // namespace ftalloc
