#include "pseudo_inverse_steps.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc::internal {

int ClampIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u) {
  const double* lower = problem.lower.data();
  const double* upper = problem.upper.data();
  double* x = u.data();
  int clamped = 0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double inside = std::clamp(x[j], lower[j], upper[j]);
    clamped += inside != x[j] ? 1 : 0;
    x[j] = inside;
  }
  return clamped;
}

double ShortenIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u, double rounding) {
  const double* lower = problem.lower.data();
  const double* upper = problem.upper.data();
  const double* preferred = problem.preferred.data();
  double* x = u.data();
  const Eigen::Index n = u.size();
  // Only an entry outside the box can need shortening, and most cycles have none.
  bool outside = false;
  for (Eigen::Index j = 0; j < n && !outside; ++j) outside = x[j] > upper[j] || x[j] < lower[j];
  // Rounding of B⁺τ is normwise (‖δu‖ ≲ ε·κ‖u − s‖): an actuator whose own step is small — a
  // degenerate box u̲ = ū, or a column B⁺ amplifies (|B⁺||r| ≫ |B⁺r|) — still carries the
  // rounding of the largest step, so each entry's slack is `rounding` of its range, |start| and
  // ‖u − s‖∞.
  double largest_step = 0.0;
  for (Eigen::Index j = 0; j < n && outside; ++j) {
    largest_step = std::max(largest_step, std::abs(x[j] - std::clamp(preferred[j], lower[j], upper[j])));
  }
  double alpha = 1.0;
  for (Eigen::Index j = 0; j < n && outside; ++j) {
    if (!(x[j] > upper[j] || x[j] < lower[j])) continue;  // slack ≥ 0: neither test can pass
    const double start = std::clamp(preferred[j], lower[j], upper[j]);
    const double step = x[j] - start;
    const double slack = RoundingSlack(rounding, lower[j], upper[j], start, largest_step);
    if (x[j] > upper[j] + slack) alpha = std::min(alpha, (upper[j] - start) / step);
    if (x[j] < lower[j] - slack) alpha = std::min(alpha, (lower[j] - start) / step);
  }
  alpha = alpha > 0.0 ? alpha : 0.0;  // (bound − start)/step is −0 when the start is on that bound
  for (Eigen::Index j = 0; j < n; ++j) {
    const double start = std::clamp(preferred[j], lower[j], upper[j]);
    // Rounding in start + α·step may land a hair outside the bound it was shortened to.
    x[j] = std::clamp(start + alpha * (x[j] - start), lower[j], upper[j]);
  }
  return alpha;
}

double ShorteningRounding(double epsilon, double error_growth) {
  return std::min(1e-2, std::max(1e-12, 64.0 * epsilon * error_growth));
}

void SetUpCorrection(const EffectiveProblem& problem, const Eigen::VectorXd& saturated, Eigen::VectorXd& tau,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper, Eigen::VectorXd& preferred,
                     Eigen::VectorXd& command) {
  tau = problem.tau;
  tau.noalias() -= problem.B * saturated;
  lower = problem.lower - saturated;
  upper = problem.upper - saturated;
  preferred.setZero();
  command.setZero();
}

Status FinishCorrection(const EffectiveProblem& problem, Status correction_status, bool used_exact_stage, int clipped,
                        const Eigen::VectorXd& saturated, const Eigen::VectorXd& command, double tolerance,
                        const char* correction, Solution* solution) {
  solution->u = saturated + command;
  ClampIntoBox(problem, solution->u);
  if (correction_status == Status::kNumericalFailure) {
    solution->SetMessage("%s: the Schur complement could not be decomposed", correction);
    solution->u = saturated;
    return correction_status;
  }
  solution->diagnostics.clipped = clipped;
  if (correction_status == Status::kMaxIterations) return correction_status;
  solution->diagnostics.penalty_stage = !used_exact_stage;
  if (DemandMet(problem, solution->u, tolerance)) return Status::kExact;
  solution->diagnostics.closest_attainable = true;  // the correction infeasible: its SLS answer
  return Status::kBestEffort;
}

Status SlsAnswerStatus(const EffectiveProblem& problem, Status solver_status, bool used_exact_stage, double tolerance,
                       Solution* solution) {
  if (solver_status == Status::kMaxIterations) {
    solution->SetMessage("stopped after %d working-set changes", solution->iterations);
    return solver_status;
  }
  solution->diagnostics.penalty_stage = !used_exact_stage;
  if (DemandMet(problem, solution->u, tolerance)) return Status::kExact;
  solution->diagnostics.closest_attainable = true;
  return Status::kBestEffort;
}

Status PseudoInverseStatus(const EffectiveProblem& problem, const Eigen::VectorXd& u,
                           double tolerance, int rank, Solution* solution) {
  solution->rank = rank;  // the message says rank < axes (Solution::message)
  return DemandMet(problem, u, tolerance) ? Status::kExact : Status::kBestEffort;
}

}  // namespace ftalloc::internal


namespace ftalloc::internal {

void CopyMultipliers(const AxisVector& demand_multiplier, const Eigen::VectorXd& bound_multiplier,
                     const Eigen::VectorXd& inverse_actuator_weight, const EffectiveProblem& problem,
                     Solution* solution) {
  solution->demand_multiplier = demand_multiplier;  // sizes on the first call only
  if (bound_multiplier.size() != problem.actuators()) {  // not a solver's n-vector: the general form
    solution->bound_multiplier = bound_multiplier;
    for (Eigen::Index j = 0; j < problem.actuators(); ++j) {
      const bool immobile = problem.lower[j] == problem.upper[j] || inverse_actuator_weight[j] == 0.0;
      if (immobile || !std::isfinite(solution->bound_multiplier[j])) solution->bound_multiplier[j] = 0.0;
    }
    return;
  }
  solution->bound_multiplier.resize(bound_multiplier.size());
  const double* lower = problem.lower.data();
  const double* upper = problem.upper.data();
  const double* weight = inverse_actuator_weight.data();
  const double* g = bound_multiplier.data();
  double* out = solution->bound_multiplier.data();
  const Eigen::Index n = problem.actuators();
  for (Eigen::Index j = 0; j < n; ++j) {
    // Non-short-circuit (&): one branch-free select per actuator. |g| ≤ max() is isfinite(g).
    const bool reported = (lower[j] != upper[j]) & (weight[j] != 0.0) &
                          (std::abs(g[j]) <= std::numeric_limits<double>::max());
    out[j] = reported ? g[j] : 0.0;
  }
}

}  // namespace ftalloc::internal
