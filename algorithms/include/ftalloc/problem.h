// One allocation cycle: the demand, the effectiveness matrix, the bounds, weights and faults.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "ftalloc/health.h"

namespace ftalloc {

// A generalized force has at most six axes (X Y Z K M N). Bounding m lets every m×m matrix of
// the allocators live in fixed-capacity storage: no heap allocation, even in Eigen's
// decompositions, which make temporaries of size m.
constexpr int kMaxAxes = 6;
using AxisVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1>;
using AxisMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxAxes, kMaxAxes>;

// Notation of DESIGN.md: B ∈ ℝ^{m×n} (m generalized-force axes, n actuators), τ ∈ ℝ^m,
// u ∈ ℝ^n, bounds u̲ ≤ u ≤ ū, preferred command u_p, W_u = diag(actuator_weight),
// W_v = diag(demand_weight), priority γ. Every allocator weighs effort by ‖W_u(u − u_p)‖², with
// a fault's priority w = exp(1/f − 1) (eq. 32) multiplying each term: W = W_u²·diag(w).
struct Problem {
  Eigen::MatrixXd B;                // m×n, generalized force per unit command
  Eigen::VectorXd tau;              // m, demanded generalized force τ
  Eigen::VectorXd lower;            // n, u̲
  Eigen::VectorXd upper;            // n, ū
  Eigen::VectorXd preferred;        // n, u_p; empty means 0
  Eigen::VectorXd actuator_weight;  // n, diag(W_u) > 0; empty means 1
  Eigen::VectorXd demand_weight;    // m, diag(W_v) > 0; empty means 1
  // WLS priority of meeting the demand over minimising effort:
  // min (u−u_p)ᵀW(u−u_p) + γ‖W_v(Bu−τ)‖². Ignored by allocators that do not solve WLS.
  double gamma = 1e6;
  std::vector<ActuatorHealth> health;  // n, or empty for all healthy
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  // Rate limits (optional; rate_limit empty = none). With them, this cycle's bounds are the
  // intersection of the position box and the rate box, as in QCAT's simulation:
  //   max(u̲, u(k−1) − ρΔt) ≤ u ≤ min(ū, u(k−1) + ρΔt).
  // When the rate box misses the position box (u(k−1) further outside it than ρΔt — after a
  // range fault, say) the position box wins: the bounds collapse onto the position bound
  // nearest u(k−1), so the command moves towards the box and never leaves it; the solution's
  // message names those actuators. Removed (failed or stuck) actuators ignore rate limits.
  Eigen::VectorXd previous_command;  // n, u(k−1) in command units; required with rate_limit
  Eigen::VectorXd rate_limit;        // n, ρ ≥ 0 in command units per second (+∞: unlimited)
  double cycle_time = 0.0;           // Δt > 0 in seconds; required with rate_limit

  bool has_rate_limits() const { return rate_limit.size() != 0; }
  int axes() const { return static_cast<int>(B.rows()); }        // m
  int actuators() const { return static_cast<int>(B.cols()); }   // n
};

// The problem an allocator's DoAllocate() sees, after validation, with every default filled
// in and the faults applied (eqs. 31–33). Removed actuators — failed (f = 0) or stuck — have a
// zero column in B, bounds [0, 0], preferred 0 and inverse weight 0; Allocator::allocate()
// writes their final command afterwards.
struct EffectiveProblem {
  Eigen::MatrixXd B;                 // m×n: B (weight-only) or B·diag(f); removed columns 0
  Eigen::VectorXd tau;               // m: τ − Σ_stuck column_i · stuck_i
  // n: range · bounds, intersected with the rate box when rate limits are given (see
  // Problem::rate_limit); [0, 0] for removed actuators.
  Eigen::VectorXd lower, upper;
  Eigen::VectorXd preferred;         // n: u_p (0 for removed actuators)
  Eigen::VectorXd actuator_weight;   // n: the caller's diag(W_u)
  // n: diag(W⁻¹), W = W_u²·diag(exp(1/f − 1)) the effort weight of every allocator (eq. 37's W),
  // kept in inverse form, ω_i / w_u,i² with ω = exp(1 − 1/f), so that it never overflows; 0 for
  // removed actuators.
  Eigen::VectorXd inverse_weight;
  Eigen::VectorXd demand_weight;     // m: diag(W_v)
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free;  // n: may the allocator move it
  double gamma = 1e6;
  int free_count = 0;
  // Bit i set: axis i has no free actuator acting on it (its row of B is exactly zero, a test
  // no other row's scale can move), so any demand on it is unattainable. Axes beyond 64 are
  // not tracked.
  std::uint64_t unreachable_axes = 0;
  // Free actuators whose rate box misses their position box this cycle (pinned at the
  // position bound nearest the previous command); 0 without rate limits.
  int rate_pinned_count = 0;
  int first_rate_pinned = -1;  // the lowest such actuator, −1 if none
  // A magnitude for scale-aware tolerances on generalized force: ‖τ‖∞ + Σ_j ‖B_j‖∞·max|bound_j|
  // (the largest |Bu| any feasible u can produce, plus the demand), in the units of τ.
  double force_scale = 0.0;
  // m: the same magnitude per axis, |τ_i| + Σ_j |B_ij|·max|bound_j| (stuck actuators at their
  // value): what that axis's own terms can justify, whatever the scale of the other rows.
  AxisVector axis_force_scale;
  // Unique per EffectiveProblemBuilder::Build() in the process; 0 for a problem made otherwise.
  // Two problems with the same non-zero id have the same B, inverse_weight, free, preferred,
  // actuator_weight, W_v and γ, byte for byte (UpdateDemand() changes only τ, the force scale
  // and, with rate limits, lower and upper): allocators key what they form from the vehicle (B⁺,
  // the WLS weights and factors) on it instead of comparing B every cycle.
  std::uint64_t actuators_id = 0;

  int axes() const { return static_cast<int>(B.rows()); }
  int actuators() const { return static_cast<int>(B.cols()); }
};

}  // namespace ftalloc
