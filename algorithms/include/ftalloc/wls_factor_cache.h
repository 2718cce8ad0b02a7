// The Cholesky factors of the WLS active set's subproblems for one problem (B, D, Γ⁻¹), kept
// per free set: S = Γ⁻¹ + B_F D_F B_Fᵀ (m×m) or the primal H_FF = D_F⁻¹ + B_FᵀΓB_F (|F|×|F|).
//
// Both depend only on B, the weights and the free set F — not on τ, u_p or the bounds — and a
// vehicle's B and weights stay the same from cycle to cycle while τ moves, so the few free sets
// its demands visit recur: at (6,8) on a fixed B, a cold solve factors about 2.4 times, the
// all-free S first every time. A factor found here is the very matrix the factorization would
// compute again (the same operations on the same bits), so the answers are unchanged bit for
// bit; only the work goes. The owner (BasicBoxActiveSet::Solve()) forgets every factor when B,
// d or c change.
//
// Capacity and storage are fixed (kCapacity entries of m×m ≤ 6×6, inside the object): no heap use.
// Replacement is first-in first-out, which is deterministic and, for the handful of free sets
// a trajectory visits, as good as least-recently-used. The free set is a 64-bit mask, so
// problems with more than 64 actuators are not cached (IsCacheable()).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "ftalloc/scalar_types.h"
#include "ftalloc/small_cholesky.h"

namespace ftalloc {

template <typename Scalar>
class WlsFactorCache {
 public:
  using AxisMatrix = typename ScalarTypes<Scalar>::AxisMatrix;

  static constexpr int kCapacity = 64;
  static constexpr int kMaxActuators = 64;

  // One factored subproblem, with what the active set derived from the factor.
  struct Factor {
    bool primal = false;             // of H_FF, else of S
    bool refine = false;             // S's condition estimate exceeds refine_condition
    int rank = 0;
    Scalar cancellation_gain = 0;    // max over F of d_j‖b_j‖₁ (S only)
    SmallCholesky<AxisMatrix> cholesky;
  };

  static bool IsCacheable(Eigen::Index actuators) { return actuators <= kMaxActuators; }

  // Forgets every factor: the owner calls it whenever B, d or c change (compared bit for bit).
  void Clear() {
    count_ = 0;
    next_ = 0;
  }

  // The factor of free set `free_set` (bit j: actuator j free), or nullptr. The keys are
  // scanned apart from the factors: a miss reads 512 bytes, not every factor.
  const Factor* Find(std::uint64_t free_set) const {
    for (int k = 0; k < count_; ++k) {
      if (free_sets_[k] == free_set) return &factors_[k];
    }
    return nullptr;
  }

  // The slot for free set `free_set`'s new factor (the oldest one's once full); the caller fills it.
  Factor& Add(std::uint64_t free_set) {
    const int slot = next_;
    next_ = (next_ + 1) % kCapacity;
    if (count_ < kCapacity) ++count_;
    free_sets_[slot] = free_set;
    return factors_[slot];
  }

  int size() const { return count_; }

 private:
  std::array<std::uint64_t, kCapacity> free_sets_{};
  std::array<Factor, kCapacity> factors_{};
  int count_ = 0, next_ = 0;
};

}  // namespace ftalloc
