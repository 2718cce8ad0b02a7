// PX4's multicopter sequential desaturation (ControlAllocationSequentialDesaturation, as PX4's
// documentation describes it), behind the Allocator interface. Assumptions and what it does on
// vehicles that are not multicopters: docs/px4-sequential-desaturation.md.
#pragma once

#include <cstdint>

#include "cold.h"
#include "factored_pseudo_inverse.h"
#include "ftalloc/allocator.h"
#include "ftalloc/allocators.h"

namespace ftalloc {

// Where the multicopter's axes are in τ (−1: the vehicle has no such axis).
struct MulticopterAxes {
  int thrust = -1;  // Z
  int roll = -1;    // K
  int pitch = -1;   // M
  int yaw = -1;     // N
};

// ftalloc's axis order is a subsequence of X Y Z K M N; from m alone: 6 → X Y Z K M N,
// 5 → X Y Z M N (the paper's AUV), 4 → Z K M N, 3 → K M N; other m: no axis known.
MulticopterAxes MulticopterAxesFor(int axes) noexcept;


// u = u_p + B⁺(τ − Bu_p) (B⁺ the fault-weighted pseudo-inverse of eq. 37), kept if inside the
// box; else that without yaw, then
// desaturated along B⁺'s columns: thrust (reduced only), roll, pitch; then yaw added and
// desaturated along its own column, once with 15 % headroom above ū, and thrust reduced again;
// finally clipped into the box. A heuristic: no optimality claim.
class Px4SequentialDesaturationAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit Px4SequentialDesaturationAllocator(Px4DesaturationOptions options = {});
  FTALLOC_COLD ~Px4SequentialDesaturationAllocator() override;
  std::string_view name() const noexcept override { return "px4-sequential-desaturation"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  // The gain k along v that brings the most saturated actuator back to its bound, plus the one
  // for the most saturated on the other side: k_min + k_max over the actuators outside [lower, upper].
  static double DesaturationGain(const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd& u, const Eigen::VectorXd& lower,
                                 const Eigen::VectorXd& upper);
  bool WithinBox(const Eigen::VectorXd& u) const;  // u̲ ≤ u ≤ ū (this cycle's box)
  // u += k v, then u += ½k' v (k' the gain after the first step) to balance the saturations;
  // `reduce_only` ≠ 0: only gains k with k·reduce_only < 0 (moving that axis back towards trim).
  void Desaturate(int axis, double reduce_only, const Eigen::VectorXd& upper, Eigen::VectorXd& u) const;

  Px4DesaturationOptions options_;
  FactoredPseudoInverse<double> pseudo_inverse_;  // kEigenMatrix: B⁺ as an n×m matrix
  std::uint64_t pseudo_inverse_id_ = 0;  // EffectiveProblem::actuators_id of pseudo_inverse_'s input
  Eigen::VectorXd residual_;             // m, τ − B u_p
  Eigen::VectorXd lower_, upper_;        // n, this cycle's box
  Eigen::VectorXd widened_upper_;        // n, ū + headroom·(ū − u̲)
};

}  // namespace ftalloc
