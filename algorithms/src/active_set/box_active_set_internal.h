// Small helpers shared by the units of BasicBoxActiveSet (box_active_set.cpp, box_subproblem.cpp,
// box_multipliers.cpp): inline, since they sit in the per-cycle loops. Internal to ftalloc::algorithms.
#pragma once

#include <limits>

#include "box_active_set.h"

namespace ftalloc::internal {

// An inverse weight below the smallest normal Scalar counts as 0 (the actuator stays at u_p):
// 1/d would overflow to ∞ and p_u/d give ∞/∞.
template <typename Scalar>
inline bool Mobile(Scalar inverse_weight) { return inverse_weight >= std::numeric_limits<Scalar>::min(); }

// The multiplier of the bound a held actuator sits at, from g = D(u − u_p) − Bᵀλ: g at u̲, −g
// at ū (≥ 0 at the optimum); 0 for the pinned.
template <typename Scalar>
inline Scalar BoundMultiplier(BoundState state, Scalar g) {
  return state == BoundState::kAtLower ? g : state == BoundState::kAtUpper ? -g : Scalar(0);
}

inline bool Held(BoundState state) { return state == BoundState::kAtLower || state == BoundState::kAtUpper; }

}  // namespace ftalloc::internal
