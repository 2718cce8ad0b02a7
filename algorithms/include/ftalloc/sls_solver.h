// Sequential least squares (SLS) and MIN-NORM on top of BoxActiveSet.
#pragma once

#include "ftalloc/box_active_set.h"
#include "ftalloc/closest_attainable_polish.h"

namespace ftalloc {

// Solves the lexicographic problem of DESIGN.md:
//   1. τ* = B u₁ with u₁ ∈ argmin ‖W_v(Bu − τ)‖ over the box, and
//   2. min ½(u − u_p)ᵀ D (u − u_p) s.t. Bu = τ*, u̲ ≤ u ≤ ū  (MIN-NORM with τ*),
// which is MIN-NORM itself whenever τ is attainable (then τ* = τ).
// Stage 1 runs BoxActiveSet on ½(u−u_p)ᵀD₁(u−u_p) + ½(Bu−τ)ᵀ(W_v²/ε)(Bu−τ) with
// D₁⁻¹ = diag(range_j²)/max (the actuators D lets move; the weights do not change τ*, and their
// dynamic range would) and ε = stage_one_regularization · max_i (B D₁⁻¹ Bᵀ)_ii: strictly convex,
// so the primal active set cannot cycle, and B u₁ is the closest attainable τ* to within O(ε)
// (the penalty form of the lexicographic problem's first stage). Stage 1's answer is then
// polished (ClosestAttainablePolish): for its final working set the exact first stage is a
// least-squares problem, τ* = B_X u_X + P_range(W_v B_F)(τ − B_X u_X), solved by QR; when the
// corrected command is still in the box and the working set still satisfies stage 1's KKT
// conditions (else a few steps of the exact stage 1's active set from there get it back), τ*
// is the closest attainable point to rounding, independent of where stage 1 started (warm =
// cold). That is done when τ is unattainable (stage 1 missed it by more than
// attainable_tolerance, or stage 2 could not meet it). Stage 2 then solves MIN-NORM with the
// equality Bu = τ* exactly (τ when stage 1 nearly met it, else the polished B u₁, or B u₁
// where the polish fails), from stage 1's point and working set (usually 0–1 iterations).
// When τ is unattainable, τ* lies on a face of the attainable set B·box whose outward normal is
// ν = W_v²(τ − τ*). Every minimiser of stage 1 holds the actuators with b_jᵀν ≠ 0 at the bound
// that pushes towards τ (they span the face's normal), so stage 2 pins them there ("face
// reduction") and solves MIN-NORM over the others, whose columns span the face. Without this,
// the bounds of those actuators and Bu = τ* are linearly dependent (LICQ fails), the
// multipliers are not unique and the active set can cycle (the vehicles' twin fins). The
// full problem's multipliers are then λ = λ_face + αν̂ with the smallest α ≥ 0 that gives the
// pinned actuators multipliers of the right sign. If stage 2 still stalls, or misses τ*, it is
// retried without the reduction, and failing that stage 1's answer is returned (the allocators
// say "penalty-stage answer"): its τ* is the closest attainable to about 1e-10, but its effort
// is D₁'s, not the stated weights', and no multipliers are reported (zeros). On the shipped vehicles and the
// property suites it no longer occurs (tests: ExactAgreement.SlsExactStageAnswersEveryVehicleDemand,
// ExactAllocators.SlsAnswersSatisfyBothStagesOptimalityWhenUnattainable).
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
  // Face reduction: an actuator stage 1 holds at a bound is pinned there for stage 2 when the
  // demand pushes it outward, b_jᵀν (ν = W_v²(τ − Bu₁)), by more than face_cosine·‖b_j‖‖ν‖
  // (stage 1 resolves b_jᵀν to about 1e-10 of that) and more than face_dominance·ε times what
  // its effort term could pull over its range, (|u_j − u_p,j| + ū_j − u̲_j)/d_j (on the face
  // b_jᵀν is O(ε·that), off it O(‖b_j‖‖ν‖)).
  double face_cosine = 1e-8;
  double face_dominance = 1e3;
  // Working-set changes allowed to stage 2 before stage 1's answer is kept; 0 means 2n + 4.
  // From stage 1's point stage 2 usually needs 0–1; but where B is nearly rank-deficient
  // stage 1 meets τ only to ~1e-8, and stage 2 first releases a bound per weak direction to
  // close that gap (MIN-NORM's inconsistency releases), then finishes: 14 changes on a 4×9 B of
  // condition 1e8 with a duplicated column, where n + 4 = 13 ended in "unattainable"
  // (data/regressions/min_norm_stage_two_cap_duplicated_column_cond_1e8.json).
  int stage_two_max_iterations = 0;
};

// The defaults above are double's (kept exactly). For float, those that are multiples of
// rounding are re-derived from ε_f = 2^-23 ≈ 1.19e-7, with the active set's own
// (BoxActiveSetOptionsFor<float>):
//  - stage_one_regularization 64 ε_f = 7.6e-6: ε must stay well above float's rounding so that
//    S (condition up to 1/ε ≈ 1.3e5) is resolved, with λ refined (ε_f·1.3e5 = 1.6e-2 contraction
//    per refinement step); it shifts τ* by about this fraction, below the 1024 ε_f demand
//    tolerance (double: 1e-12, S's condition below 1e12).
//  - attainable_tolerance 8192 ε_f = 9.8e-4: 128 × ε of stage 1 (double: 1e6 × its 1e-12).
//  - equality_tolerance 1024 ε_f = 1.2e-4: the float allocators' demand tolerance (double 1e-9).
//  - face_cosine 8192 ε_f = 9.8e-4: stage 1 resolves b_jᵀν only to about its ε (7.6e-6) in
//    float, so 128 × that (double: 1e-8, 100 × its 1e-10). face_dominance is a ratio, kept.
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
