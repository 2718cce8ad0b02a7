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
// It is two-way set-associative: a free set's mask, hashed, picks one of kSets sets of two
// entries, and a new factor replaces the older of the two — so a lookup compares two keys, not
// up to kCapacity (a linear scan of 64 cost a cold (6,8) solve ~390 instructions).
// Deterministic. 256 entries (about 89 KB in double, 50 KB in float): random demands on a fixed
// (6,8) B end on 115 different free sets (and pass through others); with 64 entries a cold
// solve still factored 0.59 times on its second pass over 512 of them, with 256 0.018 times
// (bench/README.md, 2026-12-22 "third"). Clear() is a new generation (entries of an older one
// are empty), not kCapacity writes.
// The free set is a 64-bit mask, so problems with more than 64 actuators are not cached
// (IsCacheable()).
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

  static constexpr int kCapacity = 256;
  static constexpr int kWays = 2;
  static constexpr int kSets = kCapacity / kWays;
  static constexpr int kMaxActuators = 64;

  // One factored subproblem, with what the active set derived from the factor.
  struct Factor {
    bool primal = false;             // of H_FF, else of S
    bool refine = false;             // S's condition estimate exceeds refine_condition
    int rank = 0;
    Scalar cancellation_gain = 0;    // max over F of d_j‖b_j‖₁ (S only)
    Scalar schur_diagonal_max = 0;   // max_i S_ii (S only: its norm bound, m·max S_ii)
    SmallCholesky<AxisMatrix> cholesky;
  };

  static bool IsCacheable(Eigen::Index actuators) { return actuators <= kMaxActuators; }

  // Forgets every factor: the owner calls it whenever B, d or c change (compared bit for bit).
  void Clear() {
    count_ = 0;
    if (++generation_ != 0) return;
    generation_of_.fill(0);  // wrapped after 2³² clears: 0 is "never filled", start again at 1
    generation_ = 1;
  }

  // The factor of free set `free_set` (bit j: actuator j free), or nullptr.
  const Factor* Find(std::uint64_t free_set) const {
    const int first = kWays * Set(free_set);
    for (int entry = first; entry < first + kWays; ++entry) {
      if (generation_of_[entry] == generation_ && free_sets_[entry] == free_set) return &factors_[entry];
    }
    return nullptr;
  }

  // The entry for free set `free_set`'s new factor (an empty one of its set, else the older of
  // the two); the caller fills it. `free_set` must not be kept already (Find() missed it).
  Factor& Add(std::uint64_t free_set) {
    const int set = Set(free_set);
    int way = older_way_[set];
    for (int w = kWays - 1; w >= 0; --w) {
      if (generation_of_[kWays * set + w] != generation_) way = w;  // an empty one first
    }
    const int entry = kWays * set + way;
    if (generation_of_[entry] != generation_) ++count_;
    older_way_[set] = static_cast<std::uint8_t>((way + 1) % kWays);
    free_sets_[entry] = free_set;
    generation_of_[entry] = generation_;
    return factors_[entry];
  }

  int size() const { return count_; }  // entries of this generation

 private:
  // Fibonacci hashing of the mask onto the kSets = 32 sets (its top 5 bits).
  static int Set(std::uint64_t free_set) {
    static_assert(kSets == 128, "Set() takes the top 7 bits of the product");
    return static_cast<int>((free_set * 0x9E3779B97F4A7C15ull) >> 57);
  }

  std::array<std::uint64_t, kCapacity> free_sets_{};
  std::array<std::uint32_t, kCapacity> generation_of_{};  // 0: never filled
  std::array<std::uint8_t, kSets> older_way_{};
  std::uint32_t generation_ = 1;
  int count_ = 0;
  std::array<Factor, kCapacity> factors_{};
};

}  // namespace ftalloc
