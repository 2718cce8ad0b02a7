// Sequential least squares (SLS) and MIN-NORM on top of BoxActiveSet.
#pragma once

#include "ftalloc/box_active_set.h"
#include "ftalloc/closest_attainable_polish.h"

namespace ftalloc {

// SLS (DESIGN.md): τ* = B u₁, u₁ ∈ argmin ‖W_v(Bu − τ)‖ over the box, then MIN-NORM on τ*:
// min ½(u − u_p)ᵀD(u − u_p) s.t. Bu = τ*, u̲ ≤ u ≤ ū (τ* = τ when τ is attainable).
// Stage 1: a penalty problem, polished to the exact τ*; stage 2 pins the face of B·box so its
// multipliers are unique. Derivation and fallbacks: docs/min-norm-and-sls.md, 'Stage 1', 'Stage 2'.
struct SlsOptions {
  BoxActiveSetOptions active_set;
  // ε of stage 1, relative to the largest diagonal entry of B D⁻¹ Bᵀ (on a row whose entry is
  // below 1e-4 of it, relative to its own, ×1e4). It shifts τ* by about this fraction; 1e-12
  // keeps S's condition number below 1e12.
  double stage_one_regularization = 1e-12;
  // If stage 1 misses τ by at most this (relative, as demand_tolerance), stage 2 aims at τ
  // itself rather than at B u₁, so that an attainable τ is met exactly.
  double attainable_tolerance = 1e-6;
  // Stage 2's answer is kept only if it meets τ to this (relative, as demand_tolerance).
  double equality_tolerance = 1e-9;
  // Face reduction: a held actuator is pinned for stage 2 when b_jᵀν (ν = W_v²(τ − Bu₁)) exceeds
  // face_cosine·‖b_j‖‖ν‖ (stage 1 resolves it to ~1e-10 of that) and face_dominance·ε·(|u_j − u_p,j|
  // + ū_j − u̲_j)/d_j (on the face b_jᵀν is O(ε·that), off it O(‖b_j‖‖ν‖)).
  double face_cosine = 1e-8;
  double face_dominance = 1e3;
  // Working-set changes allowed to stage 2 before stage 1's answer is kept; 0 means 2n + 4.
  // Usually 0–1, but near rank deficiency stage 2 first releases a bound per weak direction:
  // 14 on a 4×9 B of cond 1e8 (data/regressions/min_norm_stage_two_cap_duplicated_column_cond_1e8.json).
  int stage_two_max_iterations = 0;
};

// double's defaults are kept exactly; for float those that are multiples of rounding are
// re-derived from ε_f = 2^-23 (table: docs/float32.md, 'Tolerances'). ε = 64 ε_f keeps S
// (condition ≤ 1/ε) resolved in float; attainable_tolerance and face_cosine are 128 × ε (stage 1
// resolves b_jᵀν only to ~ε); equality_tolerance is float's demand tolerance 1024 ε_f.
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

// In double or float (the "-f32" allocators); instantiated for both in sls_solver.cpp.
template <typename Scalar>
class BasicSlsSolver {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;

  explicit BasicSlsSolver(SlsOptions options = SlsOptionsFor<Scalar>());
  void Resize(int axes, int actuators);

  // `u`, `state`: stage 1's start and working set in, the answer out. `resume`: a warm start;
  // stage 2 may then start from its own previous answer.
  // Returns kExact when stage 2 converged (whether or not τ was attainable; the caller
  // compares Bu with τ), kMaxIterations or kNumericalFailure.
  Status Solve(const Matrix& B, const Vector& tau, const Vector& lower,
               const Vector& upper, const Vector& preferred,
               const Vector& inverse_actuator_weight, const Vector& demand_weight,
               Scalar force_scale, Vector& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state,
               int* iterations, bool resume = false);

  // Stage 1's answer and working set of the last Solve(): where a warm start resumes stage 1.
  const Vector& stage_one_u() const { return stage_one_u_; }
  const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& stage_one_state() const { return stage_one_state_; }

  // Whether stage 1's τ* of the last Solve() was made exact for its working set.
  bool polished() const { return polished_; }
  // Whether the last answer came from the exact (equality) stage.
  bool used_exact_stage() const { return stage_two_used_; }
  // The multipliers below are those of the problem with D scaled by this: divide by it.
  double multiplier_scale() const { return multiplier_scale_; }
  // Multipliers of the last answer, of the problem with D scaled by multiplier_scale():
  // λ (m) and g_j = D_j(u_j − u_p,j) − b_jᵀλ (n, 0 where free). For stage 2's answers they
  // satisfy MIN-NORM's KKT conditions with τ* in place of τ.
  const AxisVector& demand_multiplier() const { return lambda_; }
  const Vector& bound_multiplier() const { return gradient_; }
  // Actuators stage 2 pinned to the face of the attainable set in the last Solve().
  int face_pinned() const { return face_pinned_; }

 private:
  SlsOptions options_;
  BasicBoxActiveSet<Scalar> stage_one_;
  BasicBoxActiveSet<Scalar> stage_two_;
  BasicClosestAttainablePolish<Scalar> polish_;
  Vector stage_one_inverse_demand_weight_;  // m, ε / w_v²
  Vector equality_;                          // m, zeros: Γ⁻¹ = 0
  Vector target_;                            // m, B u (scratch)
  Vector stage_two_target_;                  // m, τ*
  Vector scaled_tau_;                        // m, τ, scaled down when absurdly far out of reach
  // Far out of reach (see Solve()): 1e100 in double; in float 1e12, so that stage 1's
  // λ = Γ(τ − Bu) (Γ up to 1/ε ≈ 1.3e5 of the normalised problem) stays far below FLT_MAX,
  // while reach²/‖τ‖ = 1e-12 of the reach is still below float's rounding.
  static constexpr Scalar kFarDemand = std::is_same_v<Scalar, double> ? static_cast<Scalar>(1e100) : Scalar(1e12);
  // The last Solve() found τ unattainable with this B and box, though stage 1 came within
  // attainable_tolerance of it.
  bool hair_unattainable_ = false;
  Vector hair_tau_, hair_lower_, hair_upper_;
  Matrix hair_B_;
  Vector normalized_d_;                      // n, d / max d
  Vector stage_one_d_;                       // n, stage 1's D₁⁻¹: range² (normalised), 0 if immobile
  Vector stage_one_u_;                       // n, the penalty stage's answer (warm starts resume here)
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> stage_one_state_;
  Vector answer_one_u_;                      // n, stage 1's answer, polished when it could be; kept if stage 2 fails
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> answer_one_state_;
  bool stage_two_used_ = false;
  bool polished_ = false;
  Vector previous_two_u_;                    // n, stage 2's last answer
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> previous_two_state_;
  Vector previous_two_target_;               // m, the τ* it produced
  Eigen::Index previous_two_released_ = -1;  // the actuator its last iteration kept free on a bound
  bool previous_two_released_from_upper_ = false;
  bool previous_two_cycled_ = false;         // its Solve() met a working set again
  bool previous_face_misjudged_ = false;     // it came from the plain stage 2 after the face reduction failed
  bool has_previous_two_ = false;
  bool stalled_ = false;                              // stage 2 stalled from stalled_from_
  Vector stalled_from_, stalled_target_, stalled_lower_, stalled_upper_, stalled_preferred_;
  Vector face_lower_, face_upper_;           // n, stage 2's bounds under face reduction
  AxisVector normal_;                                 // m, ν = W_v²(τ − τ*)
  AxisVector lambda_;                                 // m, the answer's λ
  Vector gradient_;                          // n, the answer's g
  int face_pinned_ = 0;

  // Stage 1's answer (u, state) made exact (closest_attainable_polish.h); sets polished_. On
  // false u and state are untouched.
  bool PolishStageOne(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                      const Vector& demand_weight, Vector& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);
  // Stage 2 from (u, state): MIN-NORM with Bu = stage_two_target_ on [lower, upper]. True if it
  // converged and met the target; then u, state, λ and g hold its answer.
  bool SolveStageTwo(const Matrix& B, const Vector& lower, const Vector& upper,
                     const Vector& preferred, const Vector& d, const Vector& demand_weight,
                     Scalar tolerance, Vector& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state,
                     int* iterations);
  // Fills face_lower_/face_upper_ from stage 1's answer (answer_one_u_): held actuators whose bound the demand
  // holds are pinned there. Returns how many.
  int PinFace(const Matrix& B, const Vector& tau, const Vector& lower,
              const Vector& upper, const Vector& preferred, const Vector& d,
              const Vector& demand_weight, Scalar epsilon);
  // λ ← λ + αν̂ for the pinned actuators, then g from λ for every held actuator.
  void CompleteFaceMultipliers(const Matrix& B, const Vector& tau, const Vector& lower,
                               const Vector& upper, const Vector& preferred,
                               const Vector& d, const Vector& demand_weight,
                               const Vector& u, const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);
  Scalar multiplier_scale_ = 1;
};

extern template class BasicSlsSolver<double>;
extern template class BasicSlsSolver<float>;
using SlsSolver = BasicSlsSolver<double>;

}  // namespace ftalloc
