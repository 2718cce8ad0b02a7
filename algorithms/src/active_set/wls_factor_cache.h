// The Cholesky factors of the WLS active set's subproblems for one problem (B, D, Γ⁻¹), kept
// per free set: S = Γ⁻¹ + B_F D_F B_Fᵀ (m×m) or the primal H_FF = D_F⁻¹ + B_FᵀΓB_F (|F|×|F|).
// Both depend only on B, the weights and F (not τ, u_p, bounds), so a found factor is the same
// bits as a new one; the owner (BasicBoxActiveSet::Solve()) clears it when B, d or c change.
// Two-way set-associative on the hashed free-set mask (a lookup compares two keys). Its entries
// (BoxActiveSetOptions::factor_cache_entries; a factor's lower triangle, packed: 208 B each in
// double at kMaxAxes = 6, 112 in float) are allocated by Reserve(), never while solving.
// Clear() starts a new generation. Masks are 64-bit: > 64 actuators are not cached.
#pragma once

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <vector>

#include "cold.h"
#include "scalar_types.h"
#include "small_cholesky.h"

namespace ftalloc {

template <typename Scalar>
class WlsFactorCache {
 public:
  using AxisMatrix = typename ScalarTypes<Scalar>::AxisMatrix;

  static constexpr int kWays = 2;
  static constexpr int kMaxActuators = 64;

  // One factored subproblem, with what the active set derived from the factor.
  struct Factor {
    bool primal = false;             // of H_FF, else of S
    bool refine = false;             // S's condition estimate exceeds refine_condition
    std::int8_t rank = 0;            // ≤ kMaxAxes, a byte each: an entry is 112 B in float, not 120
    std::int8_t size = 0;            // k of the k×k factor
    Scalar cancellation_gain = 0;    // max over F of d_j‖b_j‖₁ (S only)
    Scalar schur_diagonal_max = 0;   // max_i S_ii (S only: its norm bound, m·max S_ii)
    // L's lower triangle (SmallCholesky::PackLower), a successful factor's.
    Scalar lower[SmallCholesky<AxisMatrix>::PackedSize(kMaxAxes)];

    void Keep(const SmallCholesky<AxisMatrix>& cholesky) {
      size = static_cast<std::int8_t>(cholesky.matrixLLT().rows());
      cholesky.PackLower(lower);
    }
    void Restore(SmallCholesky<AxisMatrix>& cholesky) const { cholesky.UnpackLower(lower, size); }
  };

  // The capacity `entries` asks for: the power of two at or below it, 0 below two.
  static int CapacityFor(int entries) { return entries < kWays ? 0 : static_cast<int>(std::bit_floor(unsigned(entries))); }

  // Holds CapacityFor(entries) factors from now on, all forgotten; allocates only when that
  // capacity changes.
  FTALLOC_COLD void Reserve(int entries) {
    const int capacity = CapacityFor(entries);
    if (capacity != capacity_) {
      capacity_ = capacity;
      entries_.assign(capacity, Entry{});
      older_way_.assign(capacity / kWays, 0);
      set_shift_ = capacity > kWays ? 64 - std::countr_zero(unsigned(capacity / kWays)) : 64;
    }
    Clear();
  }
  int capacity() const { return capacity_; }
  bool IsCacheable(Eigen::Index actuators) const { return capacity_ > 0 && actuators <= kMaxActuators; }

  // Forgets every factor: the owner calls it whenever B, d or c change (compared bit for bit).
  void Clear() {
    count_ = 0;
    if (++generation_ != 0) return;
    for (Entry& entry : entries_) entry.generation = 0;  // wrapped after 2³² clears: 0 is "never filled"
    generation_ = 1;
  }

  // The factor of free set `free_set` (bit j: actuator j free), or nullptr.
  const Factor* Find(std::uint64_t free_set) const {
    if (capacity_ == 0) return nullptr;
    const int first = kWays * Set(free_set);
    for (int k = first; k < first + kWays; ++k) {
      if (entries_[k].generation == generation_ && entries_[k].free_set == free_set) return &entries_[k].factor;
    }
    return nullptr;
  }

  // The entry for free set `free_set`'s new factor (an empty one of its set, else the older of
  // the two); the caller fills it. `free_set` must not be kept already (Find() missed it), and
  // the capacity must not be 0 (IsCacheable()).
  Factor& Add(std::uint64_t free_set) {
    const int set = Set(free_set);
    int way = older_way_[set];
    for (int w = kWays - 1; w >= 0; --w) {
      if (entries_[kWays * set + w].generation != generation_) way = w;  // an empty one first
    }
    Entry& entry = entries_[kWays * set + way];
    if (entry.generation != generation_) ++count_;
    older_way_[set] = static_cast<std::uint8_t>((way + 1) % kWays);
    entry.free_set = free_set;
    entry.generation = generation_;
    return entry.factor;
  }

  int size() const { return count_; }  // entries of this generation

 private:
  struct Entry {
    std::uint64_t free_set = 0;
    std::uint32_t generation = 0;  // 0: never filled
    Factor factor;
  };

  // Fibonacci hashing of the mask onto the capacity / 2 sets (the product's top bits).
  int Set(std::uint64_t free_set) const {
    if (set_shift_ == 64) return 0;
    return static_cast<int>((free_set * 0x9E3779B97F4A7C15ull) >> set_shift_);
  }

  std::vector<Entry> entries_;
  std::vector<std::uint8_t> older_way_;  // per set
  int capacity_ = 0;
  int set_shift_ = 64;
  std::uint32_t generation_ = 1;
  int count_ = 0;
};

}  // namespace ftalloc
