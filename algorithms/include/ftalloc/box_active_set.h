// The primal active-set method shared by the exact allocators (paper eqs. 43–49, with box
// constraints only, solved through an m×m Schur complement).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "ftalloc/free_column_qr.h"
#include "ftalloc/problem.h"
#include "ftalloc/scalar_types.h"
#include "ftalloc/small_cholesky.h"
#include "ftalloc/status.h"
#include "ftalloc/wls_factor_cache.h"

namespace ftalloc {

// Where an actuator is in the working set.
enum class BoundState : std::uint8_t {
  kFree,      // inside its bounds, moved by the subproblem
  kAtLower,   // held at u̲ (in the working set)
  kAtUpper,   // held at ū (in the working set)
  kPinned,    // u̲ = ū or removed by a fault: never free
};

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
  // rounding: it is clamped onto the bound instead of blocking the step (see Solve()).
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
  // û's working set (PolishEffort()): keeps τ_achieved, lowers the WLS objective. SLS's stage 1
  // turns it off. See docs/active-set-wls.md, 'Effort polish'.
  bool polish_effort = true;
  double effort_resolution = 1e-6;
  // WLS on the m×m S: when S's condition estimate exceeds this, λ = S⁻¹r is refined (up to five steps,
  // residual through the primal) so that the free actuators are stationary to rounding.
  double refine_condition = 1e6;
  // WLS on the m×m S: one Newton step on the free commands where forming them from a huge λ
  // (τ far out of reach) cancels more than 2¹⁶ of their range (RefineFreeCommands). SLS's
  // stage 1 turns it off: its answer only sets τ*, which the closest-attainable polish makes exact.
  bool refine_free_commands = true;
  // WLS: keep the factors of the free sets met while B, d and c stay the same (WlsFactorCache),
  // in this Solve() or a later one; the answers are the same bits either way.
  bool cache_factors = true;
  // WLS from a cold start: after the first (unconstrained) subproblem, hold every actuator it puts
  // beyond a bound at that bound at once, instead of one bound per step (see Solve()). Off in float.
  bool hold_violators_at_start = true;
};

// The defaults above are double's, kept exactly. For float those that are multiples of rounding
// are re-derived from ε_f = 2^-23; the values and why: docs/float32.md, 'Tolerances'. Kept cases:
// refine_free_commands off, data/regressions/wls_f32_newton_refinement_cycles.json; hold_violators_at_start
// off, data/regressions/wls_f32_cold_guess_holds_a_bound_its_noise_cannot_release.json.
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

// Solves  min ½(u − u_p)ᵀ D (u − u_p) + ½(Bu − τ)ᵀ Γ (Bu − τ)  s.t. u̲ ≤ u ≤ ū,
// D = diag(1/d), Γ⁻¹ = diag(c) (d, c ≥ 0): WLS d = 1/w_u², c = 1/(γ w_v²) (its objective / 2);
// MIN-NORM d = 1/w_u, c = 0 (the constraint Bu = τ). Per working set (free F, held X):
//   S λ = r,  S = Γ⁻¹ + B_F D_F⁻¹ B_Fᵀ (m×m),  r = τ − B_X u_X − B_F u_p,F,  u_F = u_p,F + D_F⁻¹ B_Fᵀ λ,
// or the primal |F|×|F| system when |F| ≤ m (WLS). Bound multiplier g_j = D_j(u_j − u_p,j) − b_jᵀλ,
// ≥ 0 at u̲, ≤ 0 at ū; d_j = 0 keeps u_j at u_p,j or the nearest bound. See docs/active-set-wls.md,
// 'The method'. Instantiated for double and float in box_active_set.cpp.
template <typename Scalar>
class BasicBoxActiveSet {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;
  using AxisMatrix = typename ScalarTypes<Scalar>::AxisMatrix;

  explicit BasicBoxActiveSet(BoxActiveSetOptions options = BoxActiveSetOptionsFor<Scalar>()) : options_(options) {}
  // Not copied or moved: factor_ points into the solver's own storage.
  BasicBoxActiveSet(const BasicBoxActiveSet&) = delete;
  BasicBoxActiveSet& operator=(const BasicBoxActiveSet&) = delete;

  // Sizes the workspace; Solve() allocates nothing afterwards.
  void Resize(int axes, int actuators) {
    if (schur_.rows() != axes || candidate_.size() != actuators) ResizeWorkspace(axes, actuators);
  }

  // Runs the method from `u` (clamped into the box) and the working set `state` (kAtLower/kAtUpper
  // held; kPinned recomputed as u̲ = ū). On return u, state, λ and g hold the last iterate.
  // Returns kExact at a KKT point, kMaxIterations at the cap. *iterations = working-set changes.
  Status Solve(const Matrix& B, const Vector& tau, const Vector& lower,
               const Vector& upper, const Vector& preferred,
               const Vector& inverse_actuator_weight, const Vector& inverse_demand_weight,
               Vector& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations);

  const AxisVector& demand_multiplier() const { return lambda_; }        // λ, m
  // WLS, after a Solve() that returned kExact: τ − Bu at the returned u, the residual λ = Γ(τ −
  // Bu) was formed from (or that RecoverMultipliers() formed it from) — the demand miss, so
  // that a caller need not form Bu again.
  const AxisVector& demand_residual() const { return residual_; }
  // The caller's name for the B, d and c of the next Solve() (WLS, a problem that stays the same
  // across cycles): a non-zero key equal to the factors' promises the same bytes and skips the
  // comparison; 0 (the default, and after each Solve()) compares them.
  void NameNextProblem(std::uint64_t key) { next_problem_key_ = key; }
  const Vector& bound_multiplier() const { return gradient_; }  // g, n (0 where free)
  int subproblem_rank() const { return rank_; }
  // MIN-NORM only (after a Solve() that returned kExact): removes from `direction` its
  // component in the span of the free actuators' columns (the range of S, to the rank
  // tolerance), leaving a direction no free actuator can act along.
  // (Equality subproblems use FreeColumnQr, WLS ones S.)
  void RemoveFreeRange(AxisVector& direction) const;
  // Anti-cycling memory (see Solve()): the actuator released just before the last iteration (−1:
  // none), left free on the bound it left, and whether a working set was met again (then minimisers
  // beyond a bound by ≤ zero_step_tolerance are clamped). ResumeReleased() hands them to the next
  // Solve() only, so that resuming from this answer takes 0 changes.
  Eigen::Index last_released() const { return last_released_; }
  bool last_released_from_upper() const { return last_released_from_upper_; }
  bool last_cycled() const { return last_cycled_; }
  void ResumeReleased(Eigen::Index actuator, bool from_upper, bool cycled) {
    resume_released_ = actuator;
    resume_released_from_upper_ = from_upper;
    resume_cycling_ = cycled;
  }
  long factorizations() const { return factorizations_; }  // times S was built and factored (not found kept)
  // WLS: working-set changes of the effort polish the last Solve() kept (not in *iterations), or
  // −1. When kept, Solve()'s u and state are polished and these are the WLS method's own, where a
  // warm start resumes: else the WLS iteration and the polish would undo each other every cycle.
  int polish_changes() const { return polish_changes_; }
  const Vector& unpolished_u() const { return polish_start_u_; }
  const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& unpolished_state() const { return polish_start_state_; }
  void ForgetFactor() {
    factor_valid_ = false;
    factor_cache_.Clear();
  }
  // WLS: the factors kept (cache_factors), for tests.
  int kept_factors() const { return factor_cache_.size(); }
  void set_max_iterations(int max_iterations) { options_.max_iterations = max_iterations; }

 private:
  // Fills candidate_ (u with the subproblem's minimiser on F) and lambda_. False if S failed.
  bool SolveSubproblem(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                       const Vector& preferred, const Vector& d, const Vector& c, const Vector& u,
                       const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, bool equality);
  // WLS by S's Cholesky factor: one Newton step on the free commands where forming them from a
  // huge λ cancelled too much (see the .cpp).
  void RefineFreeCommands(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                          const Vector& preferred, const Vector& d, const Vector& c,
                          const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);

  // max-iterations, with g zeroed: the iterate is not a KKT point, no multipliers to report.
  Status StoppedWithoutMultipliers() {
    gradient_.setZero();
    return Status::kMaxIterations;
  }
  // out = Γ r (Γ = diag(1/c), WLS): in double, r times the Γ formed once per problem
  // (demand_weight_), a multiply where a division would sit on the subproblem's critical path;
  // in float, r divided by c (float keeps its divisions: see internal::CholeskySolveInPlace).
  void ApplyDemandWeight(const AxisVector& r, const Vector& c, AxisVector& out) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      out = r.cwiseProduct(demand_weight_);
    } else {
      out = r.cwiseQuotient(c);
    }
  }
  void ResizeWorkspace(int axes, int actuators);  // Resize() when the sizes change
  // D_j·x = x/d_j (D = W = W_u²·diag(w), d its inverse): double multiplies by D_j formed with the
  // problem, keeping divisions off the multiplier passes; float divides, as ApplyDemandWeight does.
  Scalar Effort(Scalar x, const Vector& d, Eigen::Index j) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      return x * actuator_weight_[j];
    } else {
      return x / d[j];
    }
  }
  // WLS only: λ and g recomputed from the final u.
  void RecoverMultipliers(const Matrix& B, const Vector& tau, const Vector& preferred,
                          const Vector& d, const Vector& c, const Vector& u,
                          const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);

  // g_j for the held actuators from lambda_ (0 where free), each one's scale
  // |D_j⁻¹(u_j − u_p,j)| + |b_jᵀλ| in multiplier_scale_; sets *any_negative.
  void HeldMultipliers(const Matrix& B, const Vector& preferred, const Vector& d, const Vector& u,
                         const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, bool* any_negative);
  // The held actuator to release (its multiplier the most negative beyond rounding), or −1.
  Eigen::Index MostNegativeMultiplier(const Matrix& B, const Vector& tau, const Vector& c, const Vector& u,
                                      const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, bool equality);
  // WLS on the primal path: λ solved from the Schur complement instead (see the .cpp).
  bool SolveSchurMultiplier(const Matrix& B, const Vector& tau, const Vector& preferred, const Vector& d,
                            const Vector& c, const Vector& u,
                            const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);
  // WLS, λ solved from Sλ = r: the rounding floor of a held actuator's multiplier g_j, the
  // part −b_jᵀλ of it (see the .cpp).
  Scalar SolvedMultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar residual_rounding);
  Scalar SolvedMultiplierNoiseThrough(Scalar inverse_column_norm, const Matrix& B, const Vector& c, Eigen::Index j,
                                      Scalar residual_rounding) const;
  Scalar SolvedMultiplierNoiseFrom(Scalar inverse_column_norm, Scalar column_norm, Scalar lambda_norm,
                                   Scalar penalty_norm, Scalar residual_rounding) const;
  // WLS: the rounding in b_jᵀλ for held actuator j, whichever way λ was obtained; `rounding`
  // from DemandRounding() (lambda_noise_ set by it).
  Scalar MultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar rounding);
  // 4ε(‖τ‖∞ + Σ‖b_j‖∞|u_j|), the rounding of τ − Bu per axis; sets lambda_noise_ = Γ × it.
  Scalar DemandRounding(const Vector& tau, const Vector& u);
  Scalar TermsOfResidual(const Vector& tau, const Vector& u) const;
  // WLS at a KKT point: whether λ's rounding leaves the effort along B's null space unresolved
  // (effort_resolution; see the .cpp).
  bool EffortUnresolved(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                        const Vector& d, const Vector& c, const Vector& u,
                        const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state);
  void KeepWlsFactor();     // around PolishEffort: the WLS factor's description (see the .cpp)
  void RestoreWlsFactor();
  bool MovedBeyondResolution(const Vector& to, const Vector& from, const Vector& lower, const Vector& upper) const;
  // WLS: the MIN-NORM finish of polish_effort; its working-set changes in *changes.
  Status PolishEffort(const Matrix& B, const Vector& lower, const Vector& upper, const Vector& preferred,
                      const Vector& d, Vector& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state,
                      int* changes);

  BoxActiveSetOptions options_;
  AxisMatrix schur_;                      // m×m, S
  SmallCholesky<AxisMatrix> llt_;         // S when Γ⁻¹ > 0 (positive definite)
  // MIN-NORM (Γ⁻¹ = 0): QR of diag(√d_F)B_Fᵀ; WLS where S is too ill-conditioned: of
  // [diag(√d_F)B_Fᵀ; diag(√c)], S's square root.
  BasicFreeColumnQr<Scalar> column_qr_;
  AxisVector residual_;                   // m, r
  AxisVector projected_;                  // m, scratch (Γ r_X, refinement steps)
  AxisVector lambda_;                     // m, λ
  AxisVector lambda_noise_;               // m, the rounding in λ = Γ(τ − Bu)
  AxisVector column_outside_;             // m, b_j outside the free columns' range (MIN-NORM)
  AxisVector noise_direction_;            // m, S⁻¹b_j (WLS multiplier noise)
  Vector polish_tau_;                     // m, τ' = Bû (PolishEffort)
  Vector no_demand_weight_;               // m, zeros: Γ⁻¹ = 0 of MIN-NORM (PolishEffort)
  Vector polish_start_u_;                 // n, û and its working set, kept if the polish fails
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> polish_start_state_;
  AxisVector kept_factor_c_;                         // the WLS factor's description, kept
  Eigen::Matrix<bool, Eigen::Dynamic, 1> kept_factor_free_;  // across the polish
  bool kept_factor_valid_ = false, kept_factor_primal_ = false, kept_refine_ = false;
  int kept_rank_ = 0;
  AxisMatrix primal_;                     // |F|×|F|, H_FF = D_F + B_FᵀΓB_F when |F| ≤ m
  SmallCholesky<AxisMatrix> primal_llt_;
  // WLS: the Cholesky factor of the current subproblem's system (S or H_FF), where it is:
  // llt_, primal_llt_ or an entry of factor_cache_ (used in place, not copied out). Valid while
  // factor_valid_ and not schur_by_qr_. A kept entry is replaced only when a new free set is
  // factored, which first points factor_ at the solver's own factor.
  const SmallCholesky<AxisMatrix>* factor_ = nullptr;
  const SmallCholesky<AxisMatrix>* kept_factor_ = nullptr;  // factor_ across the polish
  // The factor of the S that λ was last solved from (kSolved, kRefined): factor_ on the Schur
  // path, llt_ after SolveSchurMultiplier().
  const SmallCholesky<AxisMatrix>* lambda_factor_ = nullptr;
  Scalar schur_diagonal_max_ = 0;         // max_i S_ii of the S factor_ is of (Schur path)
  Scalar lambda_schur_diagonal_max_ = 0;  // the same of the S λ was solved with (its noise bound)
  Scalar kept_schur_diagonal_max_ = 0;    // schur_diagonal_max_ across the polish
  AxisVector primal_rhs_;                 // |F|
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1> free_index_{kMaxAxes};
  Vector candidate_;             // n
  Vector newton_;                // n, D_F⁻¹g_F of RefineFreeCommands
  Vector column_size_;           // n, ‖b_j‖₁ of the factored free actuators (RefineFreeCommands)
  Vector gradient_;              // n
  Vector multiplier_scale_;      // n, the size of the two terms of each g_j
  // What the current factor of S was built from.
  Matrix factor_B_;
  Vector factor_d_;
  AxisVector factor_c_;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> factor_free_;
  // WLS: what EffortUnresolved()'s screen needs of the problem (B, c), set with factor_B_.
  struct EffortScreen {
    Scalar largest_entry = 0;          // max |B_ij|
    Scalar demand_weight_sum = 0;      // Σ 1/c_i
    Scalar largest_demand_weight = 0;  // 1 / min c_i
    Scalar largest_inverse_weight = 0; // max d_j
  };
  EffortScreen screen_;
  AxisVector demand_weight_;  // WLS: Γ = 1/c, formed with screen_ (double's ApplyDemandWeight)
  Vector actuator_weight_;     // D = 1/d of the mobile actuators (0 for the others), double's Effort()
  Vector column_size_max_;     // ‖b_j‖∞, formed with the problem (TermsOfResidual())
  bool factor_problem_set_ = false;  // factor_B_, factor_d_, factor_c_ hold a problem
  std::uint64_t factor_problem_key_ = 0;  // the caller's name for it (NameNextProblem), 0: none
  std::uint64_t next_problem_key_ = 0;
  std::uint64_t kept_factor_problem_key_ = 0;  // factor_problem_key_ across the polish
  bool factor_valid_ = false;
  bool factor_primal_ = false;   // the kept factor is of the |F|×|F| primal system
  bool schur_by_qr_ = false;     // WLS: S kept as the QR of its square root (column_qr_)
  bool refine_ = false;          // S's condition estimate exceeds refine_condition
  // How lambda_ was obtained, which sets its rounding (WLS): formed as Γ(τ − Bu) from u (the
  // primal path, the QR of S's square root), solved once from Sλ = r, or refined until the correction was
  // rounding.
  enum class LambdaSource { kFormedFromU, kSolved, kRefined };
  LambdaSource lambda_source_ = LambdaSource::kFormedFromU;
  bool lambda_at_candidate_ = false;  // lambda_ = Γ(τ − B·candidate_), formed (WLS primal, QR paths)
  static constexpr int kRefinementSteps = 5;
  static constexpr int kCycleMemory = 8;      // working sets remembered to detect a cycle
  static constexpr int kCycleWatchAfter = 4;  // changes before the watch starts
  static constexpr int kCancellationBits = 16;  // RefineFreeCommands: d_j|b_j|ᵀ|λ| > 2¹⁶ range_j
  Scalar cancellation_gain_ = 0;  // max over the factored F of d_j‖b_j‖₁ (the Schur factor's)
  Scalar smallest_range_ = 0;     // min over the actuators not pinned of ū_j − u̲_j (this Solve())
  Scalar box_size_ = 0;           // Σ_j max(|u̲_j|, |ū_j|), a bound on ‖u‖₁ (this Solve())
  Scalar root_axes_ = 0;          // √m (Resize())
  int rank_ = 0;
  int polish_changes_ = -1;
  // An actuator whose release moved it outward beyond rounding: held again and not released
  // again in this Solve() (its multiplier's sign was wrong; −1: none).
  Eigen::Index barred_release_ = -1;
  long factorizations_ = 0;
  Eigen::Index last_released_ = -1, resume_released_ = -1;
  bool last_released_from_upper_ = false, resume_released_from_upper_ = false;
  bool last_cycled_ = false, resume_cycling_ = false;
  // WLS factors of earlier free sets of the same B, d, c (≈20 KB in double): last, so that the
  // members every solve touches stay together.
  WlsFactorCache<Scalar> factor_cache_;
};

extern template class BasicBoxActiveSet<double>;
extern template class BasicBoxActiveSet<float>;
using BoxActiveSet = BasicBoxActiveSet<double>;

}  // namespace ftalloc
