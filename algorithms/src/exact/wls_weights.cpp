#include "wls_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc {

void WlsWeights::Update(const EffectiveProblem& problem) {
  if (problem.actuators_id != 0 && problem.actuators_id == actuators_id_) return;  // the same B, W, W_v, γ
  actuators_id_ = 0;  // until both are formed (a resize may throw)
  // WLS/2 = ½(u−u_p)ᵀW(u−u_p) + ½(Bu−τ)ᵀγW_v²(Bu−τ), W = W_u²·diag(w): d = W⁻¹, c = 1/(γ W_v²).
  d_ = problem.inverse_weight;
  // Weight-immobile (d = 0, held at u_p) where the effort W·x² over the farthest move x from u_p
  // would overflow: the WLS optimum moves such an actuator by d|B_jᵀλ|, below 1e-290 of x.
  // x is taken from the bounds of the cycle that formed d; a rate box changes them without
  // forming d again, which moves the decision only for actuators that cannot move anyway.
  for (Eigen::Index j = 0; hold_overflowing_effort_ && j < d_.size(); ++j) {
    const double lower = problem.lower[j], upper = problem.upper[j], preferred = problem.preferred[j];
    const double farthest = std::max({upper - lower, std::abs(upper - preferred), std::abs(lower - preferred)});
    if (d_[j] < 4.0 * farthest * farthest / std::numeric_limits<double>::max()) d_[j] = 0.0;
  }
  c_ = (problem.gamma * problem.demand_weight.cwiseAbs2()).cwiseInverse();
  actuators_id_ = problem.actuators_id;
}

namespace internal {

// γ(w_v,i τ_i)² at most DBL_MAX·2⁻⁵²: the WLS terms (λ = γW_v²(τ − Bu), its norms, the Schur
// solve's growth) then stay finite. Axes beyond are clamped there in `tau` (a copy of τ, sized
// m): that is still ~1e140 past any usual reach, where WLS saturates that axis anyway.
// Returns the first clamped axis, −1 if none (tau untouched).
int ClampUnrepresentableDemand(const EffectiveProblem& problem, Eigen::VectorXd& tau) {
  constexpr double kLargestTerm = std::numeric_limits<double>::max() * 0x1p-52;
  const double* demand = problem.tau.data();
  const double* weight = problem.demand_weight.data();
  int first = -1;
  for (Eigen::Index i = 0; i < problem.tau.size(); ++i) {
    const double weighted = weight[i] * demand[i];
    if (!(problem.gamma * weighted * weighted > kLargestTerm)) continue;
    if (first < 0) tau = problem.tau;
    first = first < 0 ? static_cast<int>(i) : first;
    tau[i] = std::copysign(std::sqrt(kLargestTerm / problem.gamma) / weight[i], demand[i]);
  }
  return first;
}

}  // namespace internal
}  // namespace ftalloc
