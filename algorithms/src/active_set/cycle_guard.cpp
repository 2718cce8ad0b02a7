#include "cycle_guard.h"

#include <algorithm>

namespace ftalloc::internal {
namespace {

// A 64-bit fingerprint of a working set (FNV-1a over the actuators' states).
std::uint64_t WorkingSetFingerprint(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  std::uint64_t hash = 14695981039346656037ull;
  for (Eigen::Index j = 0; j < state.size(); ++j) {
    hash ^= static_cast<std::uint64_t>(state[j]) + 1;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace

bool CycleGuard::Watch(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int changes) {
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

}  // namespace ftalloc::internal
