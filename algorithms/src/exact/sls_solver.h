// Sequential least squares (SLS) and MIN-NORM on top of BoxActiveSet.
#pragma once

#include "ftalloc/allocators.h"
#include "box_active_set.h"
#include "cold.h"
#include "closest_attainable_polish.h"

namespace ftalloc {

// In double or float (the "-f32" allocators); instantiated for both in sls_solver.cpp.
template <typename Scalar>
class BasicSlsSolver {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;
  using StateVector = Eigen::Matrix<BoundState, Eigen::Dynamic, 1>;

  FTALLOC_COLD explicit BasicSlsSolver(SlsOptions options = SlsOptionsFor<Scalar>());
  void Resize(int axes, int actuators);

  // `u`, `state`: stage 1's start and working set in, the answer out. `resume`: a warm start;
  // stage 2 may then start from its own previous answer. Returns kExact when stage 2 converged
  // or stage 1's answer was kept (the caller compares Bu with τ), kMaxIterations or kNumericalFailure.
  Status Solve(const Matrix& B, const Vector& tau, const Vector& lower,
               const Vector& upper, const Vector& preferred,
               const Vector& inverse_actuator_weight, const Vector& demand_weight,
               Scalar force_scale, Vector& u, StateVector& state,
               int* iterations, bool resume = false);

  // Stage 1's answer and working set of the last Solve(): where a warm start resumes stage 1.
  const Vector& stage_one_u() const { return stage_one_u_; }
  const StateVector& stage_one_state() const { return stage_one_state_; }

  // Whether stage 1's τ* of the last Solve() was made exact for its working set.
  bool polished() const { return polished_; }
  // Whether the last answer came from the exact (equality) stage.
  bool used_exact_stage() const { return stage_two_used_; }
  // The multipliers below are those of the problem with D scaled by this: divide by it.
  double multiplier_scale() const { return multiplier_scale_; }
  // Multipliers of the last answer, of the problem with D scaled by multiplier_scale():
  // λ (m) and g_j = D_j(u_j − u_p,j) − b_jᵀλ (n, 0 where free); MIN-NORM's KKT with τ* for τ.
  const AxisVector& demand_multiplier() const { return lambda_; }
  const Vector& bound_multiplier() const { return gradient_; }
  // Actuators stage 2 pinned to the face of the attainable set in the last Solve().
  int face_pinned() const { return face_pinned_; }

 private:
  // The problem of one Solve() as the stages see it, bound once: d normalised, τ within reach.
  struct ScaledProblem {
    const Matrix& B;
    const Vector& tau;            // m, τ scaled down when far out of reach (scaled_tau_)
    const Vector& lower;
    const Vector& upper;
    const Vector& preferred;
    const Vector& d;              // n, D⁻¹ / multiplier_scale_ (normalized_d_)
    const Vector& demand_weight;  // m, W_v
    Scalar force_scale;           // ‖τ‖∞ + reach: the stages' tolerances follow τ
    Scalar epsilon;               // stage 1's largest ε_i
    Scalar largest_weight;        // max W_v
    Scalar tolerance;             // equality_tolerance · force_scale · max W_v
  };
  // Stage 2's last converged answer, where a warm start may resume it.
  struct StageTwoMemory {
    bool valid = false;
    Vector u;                           // n
    StateVector state;
    Vector target;                      // m, the τ* it produced
    Eigen::Index released = -1;         // the actuator its last iteration kept free on a bound
    bool released_from_upper = false;
    bool cycled = false;                // its Solve() met a working set again
    bool face_misjudged = false;        // the plain stage 2 answered after the face reduction failed
  };
  // Where stage 2 last stalled (stage 1's answer kept): resumed there, it would stall again.
  struct StallMemory {
    bool stalled = false;
    Vector from, target, lower, upper, preferred;
  };
  // The last τ stage 1 came within attainable_tolerance of but no command met, with its B and box.
  struct HairMissMemory {
    bool unattainable = false;
    Vector tau, lower, upper;
    Matrix B;
  };

  // d / s into normalized_d_, s = multiplier_scale_: the largest d, or the geometric mean of
  // the extremes where they span more than 1/√min.
  void NormaliseInverseWeights(const Vector& inverse_actuator_weight);
  // Stage 1's D₁⁻¹ (stage_one_d_) and ε_i / w_v,i² (stage_one_inverse_demand_weight_); returns max_i ε_i.
  Scalar SetStageOneWeights(const Matrix& B, const Vector& lower, const Vector& upper, const Vector& demand_weight);
  // τ scaled down to kFarDemand × the box's reach when beyond it (scaled_tau_); returns the force scale.
  Scalar AimWithinReach(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                        Scalar force_scale);
  // Stage 1, the penalty problem whose answer u₁ sets τ*; records it as answer_one_u_.
  Status SolveStageOne(const ScaledProblem& problem, Vector& u, StateVector& state, int* iterations);
  // τ* into target_: τ when stage 1 (nearly) met it, else stage 1's Bu₁ made exact (u, state
  // follow the polish). Returns whether τ is taken as attainable.
  bool ChooseStageTwoTarget(const ScaledProblem& problem, Vector& u, StateVector& state);
  // Whether a resumed stage 2 would start where it stalled last time, on the same problem.
  bool StalledHereBefore(const ScaledProblem& problem, const Vector& u) const;
  // Stage 2 on τ* = target_ with the face reduction, then the fallbacks; u, state: the answer.
  void SolveStageTwoWithFallbacks(const ScaledProblem& problem, bool attainable, bool resume, Vector& u,
                                  StateVector& state, int* iterations);
  // Stage 2's previous answer as its start, if it still produces τ* inside [lower, upper].
  bool ResumeStageTwo(const ScaledProblem& problem, const Vector& lower, const Vector& upper, bool same_target,
                      Vector& u, StateVector& state);
  // Stage 2 from (u, state): MIN-NORM with Bu = stage_two_target_ on [lower, upper]. True if it
  // converged and met the target; then u, state, λ and g hold its answer.
  bool SolveStageTwo(const ScaledProblem& problem, const Vector& lower, const Vector& upper, Vector& u,
                     StateVector& state, int* iterations);
  // τ unattainable by a hair: stage 2 on τ* = B u₁ (polished), on the face; remembered in hair_.
  bool SolveStageTwoOnAHairMiss(const ScaledProblem& problem, Vector& u, StateVector& state, int* iterations);
  // Stage 1's answer (answer_one_u_, answer_one_state_) made exact; sets polished_.
  bool PolishStageOne(const ScaledProblem& problem);
  // Face reduction: fills face_lower_/face_upper_ from stage 1's answer, pinning the held
  // actuators whose bound the demand holds. Returns how many.
  int PinFace(const ScaledProblem& problem);
  // λ ← λ + αν̂ for the pinned actuators, then g from λ for every held actuator.
  void CompleteFaceMultipliers(const ScaledProblem& problem, const Vector& u, const StateVector& state);
  // The penalty-stage fallback: stage 1's answer, no multipliers; remembers the stall.
  void KeepStageOneAnswer(const ScaledProblem& problem, Vector& u, StateVector& state);
  // Stage 2 answered: remembers it for the next warm start.
  void RememberStageTwo(const Vector& u, const StateVector& state, bool face_misjudged);

  // A demand beyond this × the box's reach is aimed at in direction only (docs/min-norm-and-sls.md,
  // 'Far demands'): 1e100 in double, 1e12 in float.
  static constexpr Scalar kFarDemand = std::is_same_v<Scalar, double> ? static_cast<Scalar>(1e100) : Scalar(1e12);

  SlsOptions options_;
  BasicBoxActiveSet<Scalar> stage_one_;
  BasicBoxActiveSet<Scalar> stage_two_;
  BasicClosestAttainablePolish<Scalar> polish_;
  Scalar multiplier_scale_ = 1;
  Vector normalized_d_;                      // n, d / multiplier_scale_
  Vector stage_one_d_;                       // n, stage 1's D₁⁻¹: range² (normalised), 0 if immobile
  Vector stage_one_inverse_demand_weight_;   // m, ε_i / w_v,i²
  Vector scaled_tau_;                        // m, τ, scaled down when far out of reach
  Vector equality_;                          // m, zeros: Γ⁻¹ = 0
  Vector target_;                            // m, B u (scratch)
  Vector stage_two_target_;                  // m, τ*
  Vector stage_one_u_;                       // n, the penalty stage's answer (warm starts resume here)
  StateVector stage_one_state_;
  Vector answer_one_u_;                      // n, stage 1's answer, polished when it could be; kept if stage 2 fails
  StateVector answer_one_state_;
  Vector face_lower_, face_upper_;           // n, stage 2's bounds under face reduction
  AxisVector normal_;                        // m, ν = W_v²(τ − τ*)
  AxisVector lambda_;                        // m, the answer's λ
  Vector gradient_;                          // n, the answer's g
  bool stage_two_used_ = false;
  bool polished_ = false;
  int face_pinned_ = 0;
  StageTwoMemory previous_two_;
  StallMemory stall_;
  HairMissMemory hair_;
};

extern template class BasicSlsSolver<double>;
extern template class BasicSlsSolver<float>;
using SlsSolver = BasicSlsSolver<double>;

}  // namespace ftalloc
