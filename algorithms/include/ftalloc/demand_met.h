// Whether a command meets the demand: the one definition behind every allocator's kExact.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "ftalloc/problem.h"

namespace ftalloc {

// w_v,i·|(B u − τ)_i| ≤ tolerance · axis_force_scale_i · max_k w_v,k for every axis i, with
// axis_force_scale_i = |τ_i| + what the faulted box can reach on axis i
// (EffectiveProblem::axis_force_scale): scale-aware per axis.
bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance);

// The tolerance of an allocator computing in Scalar: the requested one, raised to 1024 ε of
// Scalar (Higham's γ_{mn} for the residual of a Householder solve at m = 6, n = 32, with a
// margin of 5). Double keeps 1e-5 (WLS) and 1e-9 (the others); float gives 1024 ε_f = 1.2e-4.
template <typename Scalar>
constexpr double DemandTolerance(double requested) {
  const double floor = 1024.0 * static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return requested > floor ? requested : floor;
}
// The same test of a miss already formed: `miss` (m entries) is B u − τ or τ − B u.
bool DemandMissMet(const EffectiveProblem& problem, const double* miss, double tolerance);

}  // namespace ftalloc
