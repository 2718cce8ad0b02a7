#include "pseudo_inverse_steps.h"

#include <algorithm>
#include <cmath>

namespace ftalloc::internal {

void PseudoInverseStep(const EffectiveProblem& problem, const Eigen::MatrixXd& pseudo_inverse,
                       const Eigen::VectorXd& start, Eigen::VectorXd& residual,
                       Eigen::VectorXd& u) {
  residual = problem.tau;
  residual.noalias() -= problem.B * start;  // τ − B·start
  u = start;
  u.noalias() += pseudo_inverse * residual;
}

int ClampIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u) {
  int clamped = 0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double inside = std::clamp(u[j], problem.lower[j], problem.upper[j]);
    clamped += inside != u[j] ? 1 : 0;
    u[j] = inside;
  }
  return clamped;
}

double ShortenIntoBox(const EffectiveProblem& problem, Eigen::VectorXd& u, double rounding) {
  // Rounding of B⁺τ is normwise (‖δu‖ ≲ ε·κ‖u − s‖): an actuator whose own step is small — a
  // degenerate box u̲ = ū, or a column B⁺ amplifies (|B⁺||r| ≫ |B⁺r|) — still carries the
  // rounding of the largest step, so each entry's slack is `rounding` of its range, |start| and
  // ‖u − s‖∞.
  double largest_step = 0.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    largest_step = std::max(largest_step, std::abs(u[j] - std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j])));
  }
  double alpha = 1.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double start = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
    const double step = u[j] - start;
    const double slack = rounding * (problem.upper[j] - problem.lower[j] + std::abs(start) + largest_step);
    if (u[j] > problem.upper[j] + slack) alpha = std::min(alpha, (problem.upper[j] - start) / step);
    if (u[j] < problem.lower[j] - slack) alpha = std::min(alpha, (problem.lower[j] - start) / step);
  }
  alpha = std::max(alpha, 0.0);
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double start = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
    // Rounding in start + α·step may land a hair outside the bound it was shortened to.
    u[j] = std::clamp(start + alpha * (u[j] - start), problem.lower[j], problem.upper[j]);
  }
  return alpha;
}


Status PseudoInverseStatus(const EffectiveProblem& problem, const Eigen::VectorXd& u,
                           double tolerance, int rank, Solution* solution) {
  solution->rank = rank;
  if (rank < problem.axes()) {
    solution->AppendMessage("%srank %d < %d axes after faults", solution->message().empty() ? "" : "; ",
                            rank, problem.axes());
    if (problem.unreachable_axes != 0) {
      solution->AppendMessage(" (unreachable axes:");
      for (int i = 0; i < std::min(problem.axes(), 64); ++i) {
        if ((problem.unreachable_axes >> i) & 1u) solution->AppendMessage(" %d", i);
      }
      solution->AppendMessage(")");
    }
  }
  return DemandMet(problem, u, tolerance) ? Status::kExact : Status::kBestEffort;
}

}  // namespace ftalloc::internal


namespace ftalloc::internal {

void CopyMultipliers(const AxisVector& demand_multiplier, const Eigen::VectorXd& bound_multiplier,
                     const Eigen::VectorXd& inverse_actuator_weight, const EffectiveProblem& problem,
                     Solution* solution) {
  solution->demand_multiplier = demand_multiplier;
  solution->bound_multiplier = bound_multiplier;
  for (Eigen::Index j = 0; j < problem.actuators(); ++j) {
    const bool immobile = problem.lower[j] == problem.upper[j] || inverse_actuator_weight[j] == 0.0;
    if (immobile || !std::isfinite(solution->bound_multiplier[j])) solution->bound_multiplier[j] = 0.0;
  }
}

}  // namespace ftalloc::internal
