// Steps the pseudo-inverse allocators share. Internal to ftalloc::algorithms.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "demand_met.h"
#include "ftalloc/problem.h"
#include "ftalloc/status.h"

namespace ftalloc::internal {

// Clamps u into [lower, upper]; returns how many entries moved.
int ClampIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u);

// Moves u back along the segment from clamp(preferred) towards u until it fits in the box:
// u ← s + α(u − s) with the largest α ∈ [0, 1]. Returns α. An entry beyond its bound by no more
// than `rounding` of its range plus |start| + ‖u − s‖∞ is rounding of B⁺τ (a vertex demand lands a few ulps outside), not
// a reason to shorten: it is clamped. Without this, an actuator starting on that bound (a
// push-only thruster at u_p = 0) gave α = 0/ulp = 0 and no command at all.
double ShortenIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u, double rounding);

// The `rounding` of ShortenIntoBox for a B⁺ accurate to ε·error_growth relative (κ, or κ² where
// it comes from the normal equations B W⁻¹ Bᵀ): a vertex demand lands up to that far outside, in
// one actuator order and not the other, so within 64× that an overshoot is rounding; never below
// 1e-12, and never beyond 1 % of the range (a real overshoot — τ beyond the box — is shortened
// along τ, eq. 38's alternative).
double ShorteningRounding(double epsilon, double error_growth);

// How far past a bound an entry may land by rounding alone: `rounding` of its range, |start| and
// the largest step of any entry (B⁺τ's rounding is normwise). ShortenIntoBox and the
// redistribution's saturation test.
inline double RoundingSlack(double rounding, double lower, double upper, double start, double largest_step) {
  return rounding * (upper - lower + std::abs(start) + largest_step);
}


// The paper's correction problem (eqs. 39–42) for M after T_sat: B M = τ − B T_sat within
// u̲ − T_sat ≤ M ≤ ū − T_sat, preferred M = 0, start M = 0 (every output already sized).
void SetUpCorrection(const EffectiveProblem& problem, const Eigen::VectorXd& saturated, Eigen::VectorXd& tau,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper, Eigen::VectorXd& preferred,
                     Eigen::VectorXd& command);

// The two-stage method's answer from the correction solver's: u = T_sat + M clamped into the box
// (the sum can round a hair past a bound), T_sat alone if the solver failed numerically; the
// message (`correction` names the QP) and the status: kExact when B u meets τ to `tolerance`,
// else the SLS answer of an infeasible correction, kBestEffort.
Status FinishCorrection(const EffectiveProblem& problem, Status correction_status, bool used_exact_stage, int clipped,
                        const Eigen::VectorXd& saturated, const Eigen::VectorXd& command, double tolerance,
                        const char* correction, Solution* solution);

// MIN-NORM/SLS's status from SlsSolver's (kExact or kMaxIterations) and its answer u: the cap
// reported; a penalty-stage answer said so; kExact when B u meets τ to `tolerance`, else the
// SLS answer of an unattainable τ, kBestEffort.
Status SlsAnswerStatus(const EffectiveProblem& problem, Status solver_status, bool used_exact_stage, double tolerance,
                       Solution* solution);

// kExact when the demand is met, kBestEffort otherwise; appends the rank loss (if any) to the
// message and records the rank.
Status PseudoInverseStatus(const EffectiveProblem& problem, const Eigen::VectorXd& u,
                           double tolerance, int rank, Solution* solution);

}  // namespace ftalloc::internal

namespace ftalloc::internal {

// Copies λ and the bound multipliers g of an active-set solver into the solution (sizing them on
// the first call); g is reported as 0 for actuators that cannot move (pinned, or inverse weight 0).
void CopyMultipliers(const AxisVector& demand_multiplier, const Eigen::VectorXd& bound_multiplier,
                     const Eigen::VectorXd& inverse_actuator_weight, const EffectiveProblem& problem,
                     Solution* solution);

}  // namespace ftalloc::internal
