// The built-in allocators' options, and factories that build them with options other than the
// defaults the Registry uses. Everything a user needs beside allocator.h and registry.h; the
// solvers behind them are internal to ftalloc::algorithms.
#pragma once

#include <limits>
#include <memory>
#include <vector>
#include <string_view>
#include <type_traits>

#include "ftalloc/allocator.h"

namespace ftalloc {

// The tolerance of an allocator computing in Scalar: the requested one, raised to 1024 ε of
// Scalar (Higham's γ_{mn} for the residual of a Householder solve at m = 6, n = 32, with a
// margin of 5). Double keeps 1e-5 (WLS) and 1e-9 (the others); float gives 1024 ε_f = 1.2e-4.
template <typename Scalar>
constexpr double DemandTolerance(double requested) {
  const double floor = 1024.0 * static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return requested > floor ? requested : floor;
}

// Whether an allocator keeps its working set, iterate and factor between calls.
enum class WarmStart { kCold, kWarm };

// BoxActiveSetOptions::factor_cache_entries' default.
inline constexpr int kDefaultFactorCacheEntries = 16;

struct BoxActiveSetOptions {
  // Working-set changes before giving up with kMaxIterations (the best feasible iterate is
  // returned). Each change adds or drops one bound, so 2n + 10 covers every non-cycling path
  // in practice; 0 means 4n + 20.
  int max_iterations = 0;
  // A bound multiplier g_j counts as negative (drop that bound) below −multiplier_tolerance·
  // scale_j, scale_j = |D_j(u_j − u_p,j)| + |b_jᵀλ| (the size of its own two terms), and below
  // the rounding λ carries into b_jᵀλ (WLS).
  double multiplier_tolerance = 1e-10;
  // A subproblem minimiser beyond a bound by at most this fraction of the actuator's range is
  // rounding: it is clamped onto the bound instead of blocking the step.
  double bound_tolerance = 1e-12;
  // The same for a free actuator that already sits on that bound (blocking it would be a zero
  // step): the subproblem's rounding grows with its conditioning, so this is looser.
  double zero_step_tolerance = 1e-9;
  // MIN-NORM: in the column-pivoted QR of A = diag(√d_F)B_Fᵀ (FreeColumnQr) a column whose remaining
  // norm is below this fraction of the largest is dependent: an exactly dependent one rounds to
  // ~1e-14‖A‖_F (n = 32); independent ones reach 1e-10 (cond(B) 1e8 with fault weights).
  double equality_rank_tolerance = 1e-11;
  // MIN-NORM: the free columns cannot produce τ − B_X u_X when the least-squares miss e exceeds
  // inconsistency_tolerance of ‖τ‖∞ + Σ‖b_j‖∞|u_j| (rounding ~1e-15 of it). A held actuator is then
  // released if its column's part outside the free range, b⊥, exceeds inconsistency_cosine·|b_j|
  // (~1/κ of B: 1e-8 at κ = 1e8) and points along e, moved inward, at a cosine above
  // inconsistency_alignment (e is accurate to ~1e-14 of reach).
  double inconsistency_tolerance = 1e-12;
  double inconsistency_cosine = 1e-12;
  double inconsistency_alignment = 1e-6;
  // WLS: where λ's rounding (γ ε_mach |b|²) could move an actuator along B's null space by more
  // than effort_resolution of its range, the WLS answer û is finished by MIN-NORM on τ' = Bû from
  // û's working set: keeps τ_achieved, lowers the WLS objective. SLS's stage 1 turns it off.
  // See docs/active-set-wls.md, 'Effort polish'.
  bool polish_effort = true;
  double effort_resolution = 1e-6;
  // WLS on the m×m S: when S's condition estimate exceeds this, λ = S⁻¹r is refined (up to five
  // steps, residual through the primal) so that the free actuators are stationary to rounding.
  double refine_condition = 1e6;
  // WLS on the m×m S: one Newton step on the free commands where forming them from a huge λ
  // (τ far out of reach) cancels more than 2¹⁶ of their range. SLS's stage 1 turns it off: its
  // answer only sets τ*, which the closest-attainable polish makes exact.
  bool refine_free_commands = true;
  // WLS: how many factors of the free sets met to keep while B, d and c stay the same
  // (WlsFactorCache), for this Solve() or a later one; the answers are the same bits either way.
  // Rounded down to a power of two; 0 or 1: none. Each costs 208 bytes in double, 120 in
  // float, allocated when the workspace is sized. The default suits a flight controller's RAM
  // (docs/library.md, "Memory footprint").
  int factor_cache_entries = kDefaultFactorCacheEntries;
  // WLS from a cold start: after the first (unconstrained) subproblem, hold every actuator it puts
  // beyond a bound at that bound at once, instead of one bound per step. Off in float.
  bool hold_violators_at_start = true;
};

// The defaults above are double's, kept exactly. For float those that are multiples of rounding
// are re-derived from ε_f = 2^-23; the values and why: docs/float32.md, 'Tolerances'.
template <typename Scalar>
BoxActiveSetOptions BoxActiveSetOptionsFor() {
  BoxActiveSetOptions options;
  if constexpr (!std::is_same_v<Scalar, double>) {
    constexpr double epsilon = std::numeric_limits<Scalar>::epsilon();
    options.multiplier_tolerance = 1024 * epsilon;
    options.bound_tolerance = 64 * epsilon;
    options.zero_step_tolerance = 8192 * epsilon;
    options.equality_rank_tolerance = 256 * epsilon;
    options.inconsistency_tolerance = 256 * epsilon;
    options.inconsistency_cosine = 256 * epsilon;
    options.inconsistency_alignment = 8192 * epsilon;
    options.refine_condition = 128;
    options.effort_resolution = 1024 * epsilon;
    options.refine_free_commands = false;
    options.hold_violators_at_start = false;
  }
  return options;
}

// SLS: stage 1 finds the closest attainable τ* = B u₁, u₁ ∈ argmin ‖W_v(Bu − τ)‖ over the box;
// stage 2 solves MIN-NORM on it, min ½(u − u_p)ᵀD(u − u_p) s.t. Bu = τ*, u̲ ≤ u ≤ ū, on the face
// of B·box that τ* lies on. Stages, face reduction and fallbacks: docs/min-norm-and-sls.md.
struct SlsOptions {
  BoxActiveSetOptions active_set;
  // Stage 1's ε, relative to max_i (B D₁⁻¹ Bᵀ)_ii; shifts τ* by about this fraction.
  double stage_one_regularization = 1e-12;
  // Stage 1 within this of τ (relative, as demand_tolerance): stage 2 aims at τ itself.
  double attainable_tolerance = 1e-6;
  // Stage 2's answer is kept only if it meets its target to this (relative, as demand_tolerance).
  double equality_tolerance = 1e-9;
  // Face reduction: a held actuator is pinned when b_jᵀν exceeds face_cosine·‖b_j‖‖ν‖ and
  // face_dominance·ε·(|u_j − u_p,j| + ū_j − u̲_j)/d_j, ν = W_v²(τ − Bu₁).
  double face_cosine = 1e-8;
  double face_dominance = 1e3;
  // Working-set changes allowed to stage 2 before stage 1's answer is kept; 0 means 2n + 4.
  int stage_two_max_iterations = 0;
};

// double's defaults; for float those that are multiples of rounding, from ε_f = 2^-23
// (docs/float32.md, 'Tolerances').
template <typename Scalar>
SlsOptions SlsOptionsFor() {
  SlsOptions options;
  options.active_set = BoxActiveSetOptionsFor<Scalar>();
  if constexpr (!std::is_same_v<Scalar, double>) {
    constexpr double epsilon = std::numeric_limits<Scalar>::epsilon();
    options.stage_one_regularization = 64 * epsilon;
    options.attainable_tolerance = 8192 * epsilon;
    options.equality_tolerance = 1024 * epsilon;
    options.face_cosine = 8192 * epsilon;
  }
  return options;
}

struct ActiveSetWlsOptions {
  BoxActiveSetOptions active_set;
  // Status exact when B u = τ to this (see AllocatorTraits::demand_tolerance). An attainable τ
  // leaves a WLS residual of about ‖W_v⁻¹‖² / (γ σ²), σ the smallest singular value of
  // B D^{-1/2}: 1e-5 of force_scale covers γ = 1e6 down to σ² ≈ 0.1.
  double demand_tolerance = 1e-5;
};

template <typename Scalar>
ActiveSetWlsOptions ActiveSetWlsOptionsFor() {
  ActiveSetWlsOptions options;
  options.active_set = BoxActiveSetOptionsFor<Scalar>();
  options.demand_tolerance = DemandTolerance<Scalar>(options.demand_tolerance);
  return options;
}

// compact-wls: the WLS problem of ActiveSetWlsOptions by a plain primal active set, each working
// set solved by two Householder QRs and nothing kept between them (docs/compact-wls.md). The
// defaults are double's; float's are re-derived as BoxActiveSetOptionsFor<float>'s.
struct CompactWlsOptions {
  int max_iterations = 0;               // working-set changes before kMaxIterations; 0: 4n + 20
  double multiplier_tolerance = 1e-10;  // as BoxActiveSetOptions::multiplier_tolerance
  double bound_tolerance = 1e-12;       // as BoxActiveSetOptions::bound_tolerance
  double zero_step_tolerance = 1e-9;    // the same once a working set comes back (cycling)
  // In the pivoted QR of the free columns C^-½ B_F D_F^½ (rows by decreasing size), R_kk below
  // this fraction of row k's largest entry is rounding: the demand along it is out of reach.
  double rank_tolerance = 1e-11;        // as BoxActiveSetOptions::equality_rank_tolerance
  double demand_tolerance = 1e-5;       // as ActiveSetWlsOptions::demand_tolerance
};

template <typename Scalar>
CompactWlsOptions CompactWlsOptionsFor() {
  const BoxActiveSetOptions box = BoxActiveSetOptionsFor<Scalar>();
  return {box.max_iterations, box.multiplier_tolerance, box.bound_tolerance, box.zero_step_tolerance,
          box.equality_rank_tolerance, DemandTolerance<Scalar>(CompactWlsOptions{}.demand_tolerance)};
}

struct ActiveSetSlsOptions {
  SlsOptions sls;
  double demand_tolerance = 1e-9;  // status exact when τ is met to this
};

template <typename Scalar>
ActiveSetSlsOptions ActiveSetSlsOptionsFor() {
  ActiveSetSlsOptions options;
  options.sls = SlsOptionsFor<Scalar>();
  options.demand_tolerance = DemandTolerance<Scalar>(options.demand_tolerance);
  return options;
}

// How B⁺ = D·A⁺/s is computed: A = (B/s)·D, s = max|B_ij|, D = diag(√(ω/ω_max)), ω = W⁻¹; δ the
// rank threshold (docs/pseudo-inverse.md, 'The factorizations'):
//   kSvd          QR Aᵀ = QR, SVD R = UΣVᵀ: A⁺ = QUΣ⁺Vᵀ, σ_i ≤ δσ_max dropped.
//   kCod          pivoted QR AᵀΠ = Q[R11 R12; 0 R22], R22 dropped where |R_kk| ≤ δ|R_00|,
//                 [R11 R12]ᵀ = ZT: A⁺ = Q₁T⁻¹ZᵀΠᵀ (minimum-norm least squares of the rank-k part).
//   kCholesky     pivoted Cholesky of G = AAᵀ to a pivot ≤ δ² max diag G; after rank loss
//                 G⁺ = ΠᵀL(LᵀL)⁻²LᵀΠ (least squares, as the SVD). A⁺ = AᵀG⁺. Squares κ(A).
//   kEigen        G = VΛVᵀ every call: A⁺ = AᵀVΛ⁺Vᵀ, λ_i ≤ δ²λ_max dropped. Squares κ(A).
//   kPrecomputed  B⁺ by kSvd, kept while B and W⁻¹ stay byte for byte: one product per cycle.
//   kEigenMatrix  B⁺ = W⁻¹Bᵀ·VΛ⁺Vᵀ formed in double as an n×m matrix from G = B W⁻¹ Bᵀ (eq. 37
//                 as written), λ_i ≤ rank_tolerance·λ_max dropped (no floor), kept while B and
//                 W⁻¹ compare equal (−0 == +0); applied by one GEMV. Squares κ(A).
enum class PseudoInverseMethod { kSvd, kCod, kCholesky, kPrecomputed, kEigen, kEigenMatrix };

std::string_view ToString(PseudoInverseMethod method) noexcept;  // "svd", "cod", ...

struct PseudoInverseOptions {
  // Eigenvalues λ of B W⁻¹ Bᵀ with λ ≤ rank_tolerance · λ_max are dropped (rank loss); see
  // FactoredPseudoInverse.
  double rank_tolerance = 1e-10;
  // The demand counts as met (status exact) when
  // |(W_v(B u − τ))_i| ≤ demand_tolerance · axis_force_scale_i · max_k w_v,k on every axis
  // (EffectiveProblem::axis_force_scale).
  double demand_tolerance = 1e-9;
};

// The W of eq. 37 the allocator uses.
enum class PseudoInverseWeights {
  kFault,  // W = W_u²·diag(exp(1/f − 1)) (eq. 32): EffectiveProblem::inverse_weight
  // W = I over the free actuators (failed and stuck ones removed, inverse weight 0): the plain
  // Moore–Penrose B⁺ = Bᵀ(BBᵀ)⁺, which ignores W_u and the fault priorities.
  kUnit,
};

// When B⁺ is formed again.
enum class PseudoInverseCaching {
  kEveryCall,          // factored on every call (what the factorization costs per cycle)
  kWhileSameActuators, // kept while EffectiveProblem::actuators_id stays (then B and W⁻¹ have)
};

struct RedistributedPseudoInverseOptions {
  PseudoInverseOptions pseudo_inverse;
  // Passes of "allocate, fix the saturated actuators at their bounds". Each pass fixes at least
  // one actuator, so n passes always suffice; 0 means n.
  int max_passes = 0;
};

struct PrioritizedOptions {
  // m entries, each axis's priority level: lower levels are met first (0 before 1); axes of
  // one level form a group. Empty: one group, the SLS problem.
  std::vector<int> axis_priority;
  // With axis_priority empty and m ≥ 3: the last axis (yaw, N, in ftalloc's X Y Z K M N order)
  // in a group of its own after all the others — "attitude and thrust before yaw".
  bool yaw_last = false;
  SlsOptions sls = SlsOptionsFor<double>();
  // Stages below the first: ε of the penalty ε Σ_j ((u_j − clamp(u_p,j))/range_j)² set beside
  // the group's miss Σ_i (w_v,i (Bu − τ)_i)² / max_i (w_v,i s_i)² (s_i the axis force scale);
  // shifts the group's achieved τ by about ε of its force scale.
  double stage_regularization = 1e-12;
  double demand_tolerance = 1e-9;  // status exact when τ is met to this (every axis)
};

struct Px4DesaturationOptions {
  double rank_tolerance = 1e-10;    // eigenvalues of B W⁻¹ Bᵀ kept above this × the largest (eq. 37's B⁺)
  double yaw_headroom = 0.15;       // the yaw step's upper bounds widened by this × range (PX4's 15 %)
  double demand_tolerance = 1e-9;   // status exact when τ is met to this
};

// Factories, for Scalar = double or float (the "-f32" allocators: normalised and solved in
// float, status and τ_achieved in double; docs/float32.md). Each returns the allocator the
// Registry names, built with `options`.
template <typename Scalar>
std::unique_ptr<Allocator> MakeActiveSetWls(WarmStart warm_start,
                                            const ActiveSetWlsOptions& options = ActiveSetWlsOptionsFor<Scalar>());
// "compact-wls", "compact-wls-f32": always from a cold start.
template <typename Scalar>
std::unique_ptr<Allocator> MakeCompactWls(const CompactWlsOptions& options = CompactWlsOptionsFor<Scalar>());
// declared = kMinNorm ("active-set-min-norm", warm or cold) or kSls ("active-set-sls").
template <typename Scalar>
std::unique_ptr<Allocator> MakeActiveSetSls(ProblemClass declared, WarmStart warm_start,
                                            const ActiveSetSlsOptions& options = ActiveSetSlsOptionsFor<Scalar>());
template <typename Scalar>
std::unique_ptr<Allocator> MakePseudoInverse(PseudoInverseMethod method, PseudoInverseWeights weights,
                                             PseudoInverseCaching caching, const PseudoInverseOptions& options = {});
template <typename Scalar>
std::unique_ptr<Allocator> MakeClippedPseudoInverse(const PseudoInverseOptions& options = {});
template <typename Scalar>
std::unique_ptr<Allocator> MakeRedistributedPseudoInverse(const RedistributedPseudoInverseOptions& options = {});
// The paper's two-stage method (eqs. 37–42): eq. 37, clipped, then the QP correction.
template <typename Scalar>
std::unique_ptr<Allocator> MakePseudoInverseQp(const ActiveSetSlsOptions& options = ActiveSetSlsOptionsFor<Scalar>());
// Axis groups in priority order, then least effort (docs/prioritized.md); double only.
std::unique_ptr<Allocator> MakePrioritized(WarmStart warm_start, const PrioritizedOptions& options = {});
// PX4's multicopter sequential desaturation (docs/px4-sequential-desaturation.md); double only.
std::unique_ptr<Allocator> MakePx4SequentialDesaturation(const Px4DesaturationOptions& options = {});

}  // namespace ftalloc
