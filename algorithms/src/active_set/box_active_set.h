// The primal active-set method shared by the exact allocators (paper eqs. 43–49, with box
// constraints only, solved through an m×m Schur complement). The method, its safeguards and the
// files that implement each step: docs/active-set-wls.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>

#include "ftalloc/allocators.h"
#include "cold.h"
#include "free_column_qr.h"
#include "ftalloc/problem.h"
#include "scalar_types.h"
#include "small_cholesky.h"
#include "ftalloc/status.h"
#include "wls_factor_cache.h"

namespace ftalloc {

// Where an actuator is in the working set.
enum class BoundState : std::uint8_t {
  kFree,      // inside its bounds, moved by the subproblem
  kAtLower,   // held at u̲ (in the working set)
  kAtUpper,   // held at ū (in the working set)
  kPinned,    // u̲ = ū or removed by a fault: never free
};

// Solves  min ½(u − u_p)ᵀ D (u − u_p) + ½(Bu − τ)ᵀ Γ (Bu − τ)  s.t. u̲ ≤ u ≤ ū,
// D = diag(1/d), Γ⁻¹ = diag(c) (d, c ≥ 0): WLS d = 1/w_u², c = 1/(γ w_v²) (its objective / 2);
// MIN-NORM d = 1/w_u, c = 0 (the constraint Bu = τ). Per working set (free F, held X):
//   S λ = r,  S = Γ⁻¹ + B_F D_F⁻¹ B_Fᵀ (m×m),  r = τ − B_X u_X − B_F u_p,F,  u_F = u_p,F + D_F⁻¹ B_Fᵀ λ,
// or the primal |F|×|F| system when |F| ≤ m (WLS). Bound multiplier g_j = D_j(u_j − u_p,j) − b_jᵀλ,
// ≥ 0 at u̲, ≤ 0 at ū; d_j = 0 keeps u_j at u_p,j or the nearest bound.
// Instantiated for double and float.
template <typename Scalar>
class BasicBoxActiveSet {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;
  using AxisMatrix = typename ScalarTypes<Scalar>::AxisMatrix;
  using States = Eigen::Matrix<BoundState, Eigen::Dynamic, 1>;

  FTALLOC_COLD explicit BasicBoxActiveSet(BoxActiveSetOptions options = BoxActiveSetOptionsFor<Scalar>());
  // Not copied or moved: the factor points into the solver's own storage.
  BasicBoxActiveSet(const BasicBoxActiveSet&) = delete;
  BasicBoxActiveSet& operator=(const BasicBoxActiveSet&) = delete;
  FTALLOC_COLD ~BasicBoxActiveSet();

  // Sizes the workspace (and the effort polish's solver); Solve() allocates nothing afterwards.
  void Resize(int axes, int actuators) {
    if (residual_.size() != axes || gradient_.size() != actuators) ResizeWorkspace(axes, actuators);
  }

  // Runs the method from `u` (clamped into the box) and the working set `state` (kAtLower/kAtUpper
  // held; kPinned recomputed as u̲ = ū). On return u, state, λ and g hold the last iterate.
  // Returns kExact at a KKT point, kMaxIterations at the cap. *iterations = working-set changes.
  // problem_id: the EffectiveProblem::actuators_id that B, d and c were formed from, or 0; a
  // non-zero id equal to the kept factors' promises the same bytes and skips their comparison.
  Status Solve(const Matrix& B, const Vector& tau, const Vector& lower,
               const Vector& upper, const Vector& preferred,
               const Vector& inverse_actuator_weight, const Vector& inverse_demand_weight,
               Vector& u, States& state, int* iterations, std::uint64_t problem_id = 0);

  const AxisVector& demand_multiplier() const { return lambda_; }        // λ, m
  // WLS, after a Solve() that returned kExact: τ − Bu at the returned u, the residual λ = Γ(τ −
  // Bu) was formed from — the demand miss, so that a caller need not form Bu again.
  const AxisVector& demand_residual() const { return residual_; }
  const Vector& bound_multiplier() const { return gradient_; }  // g, n (0 where free)
  int subproblem_rank() const { return factor_.rank; }
  // MIN-NORM only (after a Solve() that returned kExact): removes from `direction` its
  // component in the span of the free actuators' columns (the range of S, to the rank
  // tolerance), leaving a direction no free actuator can act along.
  void RemoveFreeRange(AxisVector& direction) const;
  // Anti-cycling memory: the actuator released just before the last iteration (−1: none), left
  // free on the bound it left, and whether a working set was met again (then minimisers beyond a
  // bound by ≤ zero_step_tolerance are clamped). ResumeReleased() hands them to the next Solve()
  // only, so that resuming from this answer takes 0 changes.
  Eigen::Index last_released() const { return last_released_; }
  bool last_released_from_upper() const { return last_released_from_upper_; }
  bool last_cycled() const { return last_cycled_; }
  void ResumeReleased(Eigen::Index actuator, bool from_upper, bool cycled) {
    resume_released_ = actuator;
    resume_released_from_upper_ = from_upper;
    resume_cycling_ = cycled;
  }
  long factorizations() const { return factorizations_; }  // times a factor was built (the polish's too)
  // WLS: working-set changes of the effort polish the last Solve() kept (not in *iterations), or
  // −1. When kept, Solve()'s u and state are polished and these are the WLS method's own, where a
  // warm start resumes: else the WLS iteration and the polish would undo each other every cycle.
  int polish_changes() const { return polish_changes_; }
  const Vector& unpolished_u() const { return polish_start_u_; }
  const States& unpolished_state() const { return polish_start_state_; }
  void ForgetFactor() {
    factor_.valid = false;
    factor_cache_.Clear();
  }
  // WLS: the factors kept (factor_cache_entries), for tests.
  int kept_factors() const { return factor_cache_.size(); }
  void set_max_iterations(int max_iterations) {
    options_.max_iterations = max_iterations;
    if (polish_) polish_->set_max_iterations(max_iterations);
  }

 private:
  // The problem of one Solve() and its iterate, bound once at its start.
  struct Problem {
    const Matrix& B;
    const Vector& tau;
    const Vector& lower;
    const Vector& upper;
    const Vector& preferred;
    const Vector& d;  // inverse actuator weights
    const Vector& c;  // inverse demand weights, Γ⁻¹
    bool equality;    // c = 0: MIN-NORM, Bu = τ (S may be singular)
    Vector& u;
    States& state;
  };
  // The factor of the current subproblem's system (S, H_FF, or the QR in column_qr_).
  struct SubproblemFactor {
    // The Cholesky factor (cholesky_->llt or ->primal_llt, computed or restored from factor_cache_), while
    // valid and not by_qr.
    const SmallCholesky<AxisMatrix>* cholesky = nullptr;
    Eigen::Matrix<bool, Eigen::Dynamic, 1> free;  // the free set it is of
    bool valid = false;
    bool primal = false;             // of the |F|×|F| primal system H_FF
    bool by_qr = false;              // WLS: S kept as the QR of its square root (column_qr_)
    bool refine = false;             // S's condition estimate exceeds refine_condition
    int rank = 0;
    Scalar schur_diagonal_max = 0;   // max_i S_ii (Schur path)
    Scalar cancellation_gain = 0;    // max over F of d_j‖b_j‖₁ (RefineFreeCommands' screen)
  };
  // The B, d and c the factors are of, and what is formed from them once.
  struct FactoredProblem {
    Matrix B;
    Vector d;
    AxisVector c;
    bool set = false;
    std::uint64_t id = 0;  // the problem_id Solve() was given with it, 0: none
    // EffortUnresolved()'s screen (WLS): max |B_ij|, Σ 1/c_i, 1 / min c_i, max d_j.
    Scalar largest_entry = 0, demand_weight_sum = 0, largest_demand_weight = 0, largest_inverse_weight = 0;
    AxisVector demand_weight;  // WLS: Γ = 1/c (double's ApplyDemandWeight)
    Vector actuator_weight;    // D = 1/d of the mobile actuators, 0 for the others (double's Effort)
    Vector column_size_max;    // ‖b_j‖∞ (TermsOfResidual)
  };
  // How lambda_ was obtained, which sets its rounding (WLS): formed as Γ(τ − Bu) from u (the
  // primal path, the QR of S's square root), solved once from Sλ = r, or refined until the
  // correction was rounding.
  enum class LambdaSource { kFormedFromU, kSolved, kRefined };
  // The ratio test's outcome (eq. 47).
  struct Step {
    Scalar length = 1;
    Eigen::Index blocking = -1;
    bool blocking_at_upper = false;
    bool clamped = false;  // some free minimiser lies outside the box
  };
  // The free set of the current working set, one pass over it.
  struct FreeSet {
    bool same_as_factor = false;
    std::uint64_t mask = 0;   // bit j: actuator j free (WlsFactorCache's key)
    Eigen::Index mobile = 0;  // free and mobile: |F| (listed in free_index_)
    bool immobile_free = false;
  };

  FTALLOC_COLD void ResizeWorkspace(int axes, int actuators);

  // The main loop's steps (box_active_set.cpp; those marked inline are defined and called there
  // only, inline since they run every iteration).
  inline bool ProjectStart(const Problem& p);  // true when nothing is held
  inline void AdoptProblem(const Problem& p, std::uint64_t problem_id);
  inline Step LongestStep(const Problem& p, Eigen::Index released, bool released_from_upper, bool cycling) const;
  inline void HoldViolators(const Problem& p, int* iterations);
  inline void TakeStep(const Problem& p, const Step& step);
  bool MissesDemand(const Problem& p) const;
  Eigen::Index ReleaseTowardsMiss(const Problem& p);
  inline bool HoldClamped(const Problem& p, Eigen::Index released_at_step);
  Status Finish(const Problem& p, bool clamped);
  bool PolishEffort(const Problem& p, int* changes);
  bool MovedBeyondResolution(const Vector& to, const Vector& from, const Vector& lower, const Vector& upper) const;

  // The subproblem (box_subproblem.cpp, inline: there only): fills candidate_ and lambda_; false
  // if it failed.
  bool SolveSubproblem(const Problem& p);
  inline FreeSet ScanFreeSet(const Problem& p);
  bool FindKeptFactor(std::uint64_t free_set);
  void FactorSubproblem(const Problem& p, const FreeSet& free, bool primal, bool cacheable);
  bool FactorPrimal(const Problem& p, Eigen::Index free_count);
  void FactorSchur(const Problem& p);
  inline bool SolvePrimal(const Problem& p, const FreeSet& free);
  inline bool SolveByColumnQr(const Problem& p);
  inline bool SolveSchur(const Problem& p);
  void RefineSchurMultiplier(const Problem& p);
  void RefineFreeCommands(const Problem& p);
  bool SolveSchurMultiplier(const Problem& p);

  // The bound multipliers and their rounding (box_multipliers.cpp).
  Eigen::Index ReleaseByMultiplier(const Problem& p);
  bool HeldMultipliers(const Problem& p);
  Eigen::Index MostNegativeMultiplier(const Problem& p);
  void RecoverMultipliers(const Problem& p);
  Scalar TermsOfResidual(const Vector& tau, const Vector& u) const;
  Scalar DemandRounding(const Vector& tau, const Vector& u);
  Scalar MultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar rounding);
  Scalar SolvedMultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar residual_rounding);
  Scalar SolvedMultiplierNoiseThrough(Scalar inverse_column_norm, const Matrix& B, const Vector& c, Eigen::Index j,
                                      Scalar residual_rounding) const;
  Scalar SolvedMultiplierNoiseFrom(Scalar inverse_column_norm, Scalar column_norm, Scalar lambda_norm,
                                   Scalar penalty_norm, Scalar residual_rounding) const;
  bool EffortUnresolved(const Problem& p);
  Scalar EffortNoiseBound(const Problem& p) const;

  // max-iterations, with g zeroed: the iterate is not a KKT point, no multipliers to report.
  Status StoppedWithoutMultipliers() {
    gradient_.setZero();
    return Status::kMaxIterations;
  }
  // out = Γ r (Γ = diag(1/c), WLS): double multiplies by the Γ formed with the problem, keeping a
  // division off the subproblem's critical path; float divides (see internal::CholeskySolveInPlace).
  void ApplyDemandWeight(const AxisVector& r, const Vector& c, AxisVector& out) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      out = r.cwiseProduct(problem_.demand_weight);
    } else {
      out = r.cwiseQuotient(c);
    }
  }
  // D_j·x = x/d_j: double multiplies by D_j formed with the problem; float divides.
  Scalar Effort(Scalar x, const Vector& d, Eigen::Index j) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      return x * problem_.actuator_weight[j];
    } else {
      return x / d[j];
    }
  }

  BoxActiveSetOptions options_;
  // The Cholesky subproblems of WLS (Γ⁻¹ > 0); null in the effort polish's solver, which solves
  // MIN-NORM by column_qr_ only.
  struct CholeskyStorage {
    AxisMatrix schur;                      // m×m, S
    SmallCholesky<AxisMatrix> llt;         // S (positive definite)
    AxisMatrix primal;                     // |F|×|F|, H_FF = D_F + B_FᵀΓB_F when |F| ≤ m
    SmallCholesky<AxisMatrix> primal_llt;
  };
  std::unique_ptr<CholeskyStorage> cholesky_;
  // What one Solve() writes before it reads, and a QR factor that a warm start keeps only when
  // no effort polish ran: the polish's solver borrows its owner's (it runs at the owner's end,
  // which then forms λ and g again), so that a WLS solver holds one, not two.
  struct Scratch {
    // MIN-NORM (Γ⁻¹ = 0): QR of diag(√d_F)B_Fᵀ; WLS where S is too ill-conditioned: of
    // [diag(√d_F)B_Fᵀ; diag(√c)], S's square root.
    BasicFreeColumnQr<Scalar> column_qr;
    AxisVector projected;        // m, Γ r_X, refinement steps
    AxisVector lambda_noise;     // m, the rounding in λ = Γ(τ − Bu)
    AxisVector column_outside;   // m, b_j outside the free columns' range (MIN-NORM)
    AxisVector noise_direction;  // m, S⁻¹b_j (WLS multiplier noise)
    AxisVector primal_rhs;       // |F|
    Vector candidate;            // n
    Vector newton;               // n, D_F⁻¹g_F of RefineFreeCommands
    Vector multiplier_scale;     // n, the size of the two terms of each g_j
  };
  FTALLOC_COLD BasicBoxActiveSet(BoxActiveSetOptions options, Scratch& borrowed);  // the effort polish's
  FTALLOC_COLD void ResizeScratch(int axes, int actuators);

  std::unique_ptr<Scratch> own_scratch_;  // null when borrowed
  bool borrows() const { return own_scratch_ == nullptr; }
  Scratch& scratch_;
  BasicFreeColumnQr<Scalar>& column_qr_ = scratch_.column_qr;
  AxisVector& projected_ = scratch_.projected;
  AxisVector& lambda_noise_ = scratch_.lambda_noise;
  AxisVector& column_outside_ = scratch_.column_outside;
  AxisVector& noise_direction_ = scratch_.noise_direction;
  AxisVector& primal_rhs_ = scratch_.primal_rhs;
  Vector& candidate_ = scratch_.candidate;
  Vector& newton_ = scratch_.newton;
  Vector& multiplier_scale_ = scratch_.multiplier_scale;
  AxisVector residual_;                   // m, r
  AxisVector lambda_;                     // m, λ
  Vector polish_tau_;                     // m, τ' = Bû (PolishEffort)
  Vector no_demand_weight_;               // m, zeros: Γ⁻¹ = 0 of MIN-NORM (PolishEffort)
  Vector polish_start_u_;                 // n, û and its working set, kept if the polish fails
  States polish_start_state_;
  SubproblemFactor factor_;
  // λ's origin: how it was obtained, the factor of the S it was solved from (factor_'s on the
  // Schur path, cholesky_->llt after SolveSchurMultiplier()) and that S's max_i S_ii (its noise bound).
  LambdaSource lambda_source_ = LambdaSource::kFormedFromU;
  const SmallCholesky<AxisMatrix>* lambda_factor_ = nullptr;
  Scalar lambda_schur_diagonal_max_ = 0;
  bool lambda_at_candidate_ = false;  // lambda_ = Γ(τ − B·candidate_), formed (WLS primal, QR paths)
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1> free_index_{kMaxAxes};
  Vector column_size_;           // n, ‖b_j‖₁ of the factored free actuators (RefineFreeCommands)
  Vector gradient_;              // n
  FactoredProblem problem_;
  static constexpr int kRefinementSteps = 5;
  static constexpr int kCancellationBits = 16;  // RefineFreeCommands: d_j|b_j|ᵀ|λ| > 2¹⁶ range_j
  Scalar smallest_range_ = 0;     // min over the actuators not pinned of ū_j − u̲_j (this Solve())
  Scalar box_size_ = 0;           // Σ_j max(|u̲_j|, |ū_j|), a bound on ‖u‖₁ (this Solve())
  Scalar root_axes_ = 0;          // √m (Resize())
  int polish_changes_ = -1;
  // An actuator whose release moved it outward beyond rounding: held again and not released
  // again in this Solve() (its multiplier's sign was wrong; −1: none).
  Eigen::Index barred_release_ = -1;
  long factorizations_ = 0;
  // Problems adopted with new B, d or c (AdoptProblem): the effort polish's problem_id, so that
  // its solver keeps no copy of B and d.
  std::uint64_t adoptions_ = 0;
  Eigen::Index last_released_ = -1, resume_released_ = -1;
  bool last_released_from_upper_ = false, resume_released_from_upper_ = false;
  bool last_cycled_ = false, resume_cycling_ = false;
  // WLS: the MIN-NORM solver of the effort polish (polish_effort), sized with this one.
  std::unique_ptr<BasicBoxActiveSet> polish_;
  // WLS factors of earlier free sets of the same B, d, c (their storage on the heap).
  WlsFactorCache<Scalar> factor_cache_;
};

extern template class BasicBoxActiveSet<double>;
extern template class BasicBoxActiveSet<float>;
using BoxActiveSet = BasicBoxActiveSet<double>;

}  // namespace ftalloc
