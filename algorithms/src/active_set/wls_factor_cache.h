// The Cholesky factors of the WLS active set's subproblems for one problem (B, D, Γ⁻¹), kept
// per free set: S = Γ⁻¹ + B_F D_F B_Fᵀ (m×m) or the primal H_FF = D_F⁻¹ + B_FᵀΓB_F (|F|×|F|).
// Both depend only on B, the weights and F (not τ, u_p, bounds), so a found factor is the same
// bits as a new one; the owner (BasicBoxActiveSet::Solve()) clears it when B, d or c change.
// Fixed storage, no heap; two-way set-associative on the hashed free-set mask (a lookup compares
// two keys). 256 entries (≈ 89 KB double): random demands on a fixed (6,8) B end on ~115 free
// sets. Clear() starts a new generation. Masks are 64-bit: > 64 actuators are not cached.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "scalar_types.h"
#include "small_cholesky.h"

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
