// Checks a Problem before any allocator sees it. Never allocates, never throws.
#pragma once

#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/status.h"

namespace ftalloc {

// Returns true when `problem` is well formed; otherwise false, with `solution`'s message naming
// the field and why, e.g. "lower[2] = 3 > upper[2] = 1". Rejected: empty B; more than kMaxAxes
// rows; NaN or Inf; sizes that disagree with B; lower > upper; weights ≤ 0 or outside [1e-50,
// 1e50]; γ ≤ 0 or > 1e100; effectiveness outside [0, 1]; range outside (0, 1]; a stuck value
// outside the box; every actuator failed; rate limits not of size n, NaN or negative, a
// previous_command not finite, cycle_time not finite or ≤ 0, or either without rate_limit.
bool ValidateProblem(const Problem& problem, Solution* solution) noexcept;

// ValidateProblem's checks of the fields that change every cycle — τ, demand_weight, γ and,
// with rate limits, previous_command — only:
// enough for a problem whose other fields equal those of one that passed ValidateProblem.
bool ValidateDemand(const Problem& problem, Solution* solution) noexcept;

// The per-cycle interface's checks (Allocator::set_vehicle …): a vehicle is a Problem whose τ
// may be empty; B and health alone, for a vehicle that passed (sizes checked by the caller);
// a cycle's τ and, with rate limits, u(k−1), finite (sizes checked by the caller).
bool ValidateVehicle(const Problem& vehicle, Solution* solution) noexcept;
bool ValidateEffectiveness(const Eigen::MatrixXd& B, Solution* solution) noexcept;
bool ValidateHealth(const std::vector<ActuatorHealth>& health, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, Solution* solution) noexcept;
bool ValidateCycleDemand(const Eigen::VectorXd& tau, const Eigen::VectorXd* previous_command,
                         Solution* solution) noexcept;

}  // namespace ftalloc
