// The least attainable miss min ‖W_v(B u − τ)‖₂ over the faulted box, by a solver of its own
// (bounded-variable least squares, Stark & Parker 1995, in long double) that shares no code with
// the ranked allocators: the reference recommend measures every allocator's excess against.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ftalloc/problem.h"

namespace ftalloc::reference {

// The optimality test of the answer: with g = (W_v B)ᵀ W_v(B u − τ), the gradient of
// ½‖W_v(Bu − τ)‖², g_j = 0 on a free actuator, g_j ≥ 0 at its lower bound, g_j ≤ 0 at its upper
// one, each to within this fraction of ‖W_v B_j‖₂ · MissScale (unitless).
inline constexpr double kLeastMissKktTolerance = 1e-11;

struct LeastMiss {
  double miss = 0.0;  // ‖W_v(B u* − τ)‖₂ in the units of τ, the faulted B and τ (EffectiveProblem)
  // The worst violation of the conditions above, as that fraction; the answer is trusted when
  // it is ≤ kLeastMissKktTolerance.
  double kkt_violation = 0.0;
  bool kkt_holds = false;
  int iterations = 0;  // working-set changes
};

class LeastMissSolver {
 public:
  // `faulted`: EffectiveProblemBuilder::effective(), built or updated for this demand. Removed
  // actuators and those with lower = upper stay at their bound.
  LeastMiss Solve(const EffectiveProblem& faulted);

 private:
  using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  enum class Place : signed char { kFree, kLower, kUpper };

  void Setup(const EffectiveProblem& faulted);
  bool SolveOnFree(int* iterations, int limit);
  int MostDescending(const std::vector<bool>& blocked) const;
  long double Objective() const;
  double KktViolation() const;

  LongMatrix A_;  // m×p: W_v B over the p movable actuators
  LongVector b_;  // m: W_v τ less the fixed actuators' force
  LongVector lower_, upper_, x_, gradient_;
  LongVector column_scale_;  // p: ‖A_j‖₂ · MissScale, what a gradient entry is judged against
  std::vector<Place> place_;
};

}  // namespace ftalloc::reference
