// The working-set memory of one BasicBoxActiveSet::Solve(): a cycle is a working set met again,
// e.g. on a degenerate vertex where two bounds' multipliers are not unique. Internal to
// ftalloc::algorithms.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "ftalloc/box_active_set.h"

namespace ftalloc::internal {

class CycleGuard {
 public:
  static constexpr int kMemory = 8;      // working sets remembered
  static constexpr int kWatchAfter = 4;  // working-set changes before the watch starts

  // `cycling`: a cycle was seen already (resumed from the last Solve()).
  explicit CycleGuard(bool cycling) : cycling_(cycling) {}

  // Before each subproblem, after `changes` working-set changes: notes `state`. A repeat turns
  // cycling on (minimisers beyond a bound by ≤ zero_step_tolerance are then clamped); a repeat
  // while cycling returns false: the rest of the cap would be spent the same way.
  bool Watch(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int changes);
  bool cycling() const { return cycling_; }

 private:
  std::array<std::uint64_t, kMemory> seen_{};  // fingerprints (FNV-1a over the states)
  int seen_count_ = 0;
  bool cycling_;
};

}  // namespace ftalloc::internal
