#include "cycle_guard.h"

namespace ftalloc::internal {

std::uint64_t CycleGuard::WorkingSetFingerprint(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  std::uint64_t hash = 14695981039346656037ull;
  for (Eigen::Index j = 0; j < state.size(); ++j) {
    hash ^= static_cast<std::uint64_t>(state[j]) + 1;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace ftalloc::internal
