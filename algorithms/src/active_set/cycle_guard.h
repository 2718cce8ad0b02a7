// The working-set memory of one BasicBoxActiveSet::Solve(): a cycle is a working set met again,
// e.g. on a degenerate vertex where two bounds' multipliers are not unique. Internal to
// ftalloc::algorithms.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>

#include "box_active_set.h"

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
  bool Watch(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int changes) {
    if (changes < kWatchAfter) return true;
    const std::uint64_t fingerprint = WorkingSetFingerprint(state);
    bool repeated = false;
    for (int k = 0; k < std::min(seen_count_, kMemory) && !repeated; ++k) repeated = seen_[k] == fingerprint;
    if (repeated && cycling_) return false;
    if (repeated) {
      cycling_ = true;
      seen_count_ = 0;  // watched again from here
    }
    seen_[seen_count_++ % kMemory] = fingerprint;
    return true;
  }
  bool cycling() const { return cycling_; }

  // A 64-bit fingerprint of a working set (FNV-1a over the actuators' states).
  static std::uint64_t WorkingSetFingerprint(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);

 private:
  std::array<std::uint64_t, kMemory> seen_{};  // fingerprints of the working sets met
  int seen_count_ = 0;
  bool cycling_;
};

}  // namespace ftalloc::internal
