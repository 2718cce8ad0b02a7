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

}  // namespace ftalloc
