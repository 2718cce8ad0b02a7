// BasicBoxActiveSet: the main loop and its steps (the ratio test, holding and releasing bounds,
// the effort polish). The subproblem: box_subproblem.cpp; the multipliers: box_multipliers.cpp.
#include "box_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "box_active_set_internal.h"
#include "cycle_guard.h"
#include "small_kernels.h"

namespace ftalloc {

using internal::Mobile;

template <typename Scalar>
BasicBoxActiveSet<Scalar>::BasicBoxActiveSet(BoxActiveSetOptions options)
    : options_(options),
      cholesky_(std::make_unique<CholeskyStorage>()),
      own_scratch_(std::make_unique<Scratch>()),
      scratch_(*own_scratch_) {}

template <typename Scalar>
BasicBoxActiveSet<Scalar>::BasicBoxActiveSet(BoxActiveSetOptions options, Scratch& borrowed)
    : options_(options), scratch_(borrowed) {}

template <typename Scalar>
BasicBoxActiveSet<Scalar>::~BasicBoxActiveSet() = default;

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::ResizeScratch(int axes, int actuators) {
  for (AxisVector* v : {&projected_, &lambda_noise_, &column_outside_, &noise_direction_, &primal_rhs_}) {
    v->resize(axes);
  }
  candidate_.resize(actuators);
  newton_.resize(actuators);
  multiplier_scale_.setZero(actuators);
  column_qr_.Resize(axes, actuators);
}

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::ResizeWorkspace(int axes, int actuators) {
  root_axes_ = std::sqrt(static_cast<Scalar>(axes));
  if (cholesky_) {
    cholesky_->schur.resize(axes, axes);
    cholesky_->primal.resize(axes, axes);
  }
  residual_.resize(axes);
  lambda_.resize(axes);
  column_size_.resize(actuators);
  gradient_.setZero(actuators);
  if (!borrows()) {  // a borrower works in its owner's scratch and is told its B and d by id
    ResizeScratch(axes, actuators);
    problem_.B.resize(axes, actuators);
    problem_.d.resize(actuators);
  }
  problem_.c.resize(axes);
  if constexpr (std::is_same_v<Scalar, double>) problem_.actuator_weight.resize(actuators);  // Effort()'s
  problem_.column_size_max.resize(actuators);
  problem_.set = false;
  factor_.free.setConstant(actuators, false);  // read by ScanFreeSet even before a factor exists
  factor_.valid = false;
  factor_cache_.Reserve(options_.factor_cache_entries);
  if (options_.polish_effort) {
    no_demand_weight_.setZero(axes);
    polish_tau_.resize(axes);
    polish_start_u_.resize(actuators);
    polish_start_state_.resize(actuators);
    if (!polish_) {
      BoxActiveSetOptions polish_options = options_;
      polish_options.polish_effort = false;  // it solves MIN-NORM, which has no polish
      polish_options.factor_cache_entries = 0;  // nor kept factors (QR per free set)
      polish_.reset(new BasicBoxActiveSet(polish_options, scratch_));
    }
    polish_->Resize(axes, actuators);
  }
}

template <typename Scalar>
Status BasicBoxActiveSet<Scalar>::Solve(const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                                        const Vector& preferred, const Vector& d, const Vector& c, Vector& u,
                                        States& state, int* iterations, std::uint64_t problem_id) {
  const Problem p{B, tau, lower, upper, preferred, d, c, c.maxCoeff() == 0.0, u, state};
  const bool none_held = ProjectStart(p);  // a cold start (see guess_working_set)
  barred_release_ = -1;
  AdoptProblem(p, problem_id);
  const Eigen::Index n = B.cols();
  const int max_iterations = options_.max_iterations > 0 ? options_.max_iterations : static_cast<int>(4 * n + 20);
  *iterations = 0;
  if (!p.equality) polish_changes_ = -1;
  // Anti-cycling: the actuator whose bound the last iteration dropped (or, resuming, the last
  // Solve()'s) cannot block at the bound it left; and the working sets met (CycleGuard).
  Eigen::Index released =
      resume_released_ >= 0 && resume_released_ < n && state[resume_released_] == BoundState::kFree ? resume_released_
                                                                                                    : -1;
  bool released_from_upper = resume_released_from_upper_;
  resume_released_ = -1;
  internal::CycleGuard guard(resume_cycling_);
  resume_cycling_ = false;
  // A cold WLS start: the first subproblem is the unconstrained optimum, and the actuators it
  // puts beyond their bounds are held there all at once (HoldViolators).
  bool guess_working_set =
      options_.hold_violators_at_start && !p.equality && released < 0 && !guard.cycling() && none_held;
  while (true) {
    last_released_ = released;
    last_released_from_upper_ = released_from_upper;
    if (!guard.Watch(state, *iterations)) return StoppedWithoutMultipliers();
    last_cycled_ = guard.cycling();
    if (!SolveSubproblem(p)) return Status::kNumericalFailure;
    const Step step = LongestStep(p, released, released_from_upper, guard.cycling());
    if (step.blocking >= 0 && guess_working_set) {
      HoldViolators(p, iterations);
      guess_working_set = false;
      continue;
    }
    guess_working_set = false;
    if (step.blocking >= 0) {
      if (*iterations >= max_iterations) return StoppedWithoutMultipliers();  // not computed for this iterate
      TakeStep(p, step);
      released = -1;
      ++*iterations;
      continue;
    }
    for (Eigen::Index j = 0; j < n; ++j) {  // the full step
      if (state[j] == BoundState::kFree) u[j] = std::clamp(candidate_[j], lower[j], upper[j]);
    }
    const Eigen::Index released_at_step = released;
    released = -1;
    Eigen::Index release;
    if (p.equality && MissesDemand(p)) {
      release = ReleaseTowardsMiss(p);
      if (release < 0) {
        gradient_.setZero();  // no KKT point of this problem: no multipliers to report
        return Status::kExact;
      }
    } else {
      release = ReleaseByMultiplier(p);
      if (release < 0 && step.clamped && !guard.cycling() && HoldClamped(p, released_at_step)) {
        if (*iterations >= max_iterations) return StoppedWithoutMultipliers();
        ++*iterations;
        continue;
      }
      if (release < 0) return p.equality ? Status::kExact : Finish(p, step.clamped);
    }
    if (*iterations >= max_iterations) {
      return StoppedWithoutMultipliers();  // this working set is not optimal: no multipliers to report
    }
    released = release;
    released_from_upper = state[release] == BoundState::kAtUpper;
    state[release] = BoundState::kFree;
    ++*iterations;
  }
}

// Projects the start onto the (possibly new) bounds: a stale warm start stays usable. Sets the
// smallest range and the box's size; true when every actuator is free or pinned.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::ProjectStart(const Problem& p) {
  const Vector &lower = p.lower, &upper = p.upper;
  Vector& u = p.u;
  States& state = p.state;
  smallest_range_ = std::numeric_limits<Scalar>::infinity();
  bool none_held = true;
  Scalar box_size = 0;  // Σ_j max(|u̲_j|, |ū_j|) ≥ ‖u‖₁ for every u in the box
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    box_size += std::max(std::abs(lower[j]), std::abs(upper[j]));
    if (lower[j] == upper[j]) {
      state[j] = BoundState::kPinned;
      u[j] = lower[j];
      continue;
    }
    smallest_range_ = std::min(smallest_range_, upper[j] - lower[j]);
    if (state[j] == BoundState::kPinned) state[j] = BoundState::kFree;
    if (state[j] == BoundState::kAtLower) u[j] = lower[j];
    if (state[j] == BoundState::kAtUpper) u[j] = upper[j];
    u[j] = std::clamp(u[j], lower[j], upper[j]);
    none_held = none_held && state[j] == BoundState::kFree;
  }
  box_size_ = box_size;
  return none_held;
}

// Every factor kept — the current one, and WLS's per free set (factor_cache_) — is of the B, d
// and c it was built from: forgotten when they change (compared bit for bit, or the same id).
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::AdoptProblem(const Problem& p, std::uint64_t problem_id) {
  const Matrix& B = p.B;
  const Vector &d = p.d, &c = p.c;
  FactoredProblem& kept = problem_;
  const bool same_id = problem_id != 0 && problem_id == kept.id && kept.set;
  if (!same_id &&
      !(kept.set && internal::SameBytes(kept.B, B) && internal::SameBytes(kept.d, d) && internal::SameBytes(kept.c, c))) {
    kept.set = true;
    ++adoptions_;
    if (!borrows()) {
      kept.B = B;
      kept.d = d;
    }
    kept.c = c;
    factor_.valid = false;
    // ‖b_j‖∞ per column and max |B_ij| in one pass over B (raw: m ≤ 6, the expressions cost more).
    Scalar largest_entry = 0;
    for (Eigen::Index j = 0; j < B.cols(); ++j) {
      const Scalar* column = B.data() + j * B.rows();
      Scalar column_max = 0;
      for (Eigen::Index i = 0; i < B.rows(); ++i) column_max = std::max(column_max, std::abs(column[i]));
      kept.column_size_max[j] = column_max;
      largest_entry = std::max(largest_entry, column_max);
    }
    if (!p.equality) {
      factor_cache_.Clear();
      kept.largest_entry = largest_entry;
      kept.demand_weight = c.cwiseInverse();  // Γ
      kept.demand_weight_sum = kept.demand_weight.sum();
      kept.largest_demand_weight = Scalar(1) / c.minCoeff();
      kept.largest_inverse_weight = d.maxCoeff();
    }
    if constexpr (std::is_same_v<Scalar, double>) {
      for (Eigen::Index j = 0; j < B.cols(); ++j) {
        kept.actuator_weight[j] = Mobile(d[j]) ? Scalar(1) / d[j] : Scalar(0);  // D
      }
    }
  }
  kept.id = problem_id;
}

// The largest step towards the subproblem's minimiser that stays in the box (eq. 47). The
// actuator released last cannot block at the bound it left (an outward minimiser after a
// negative multiplier is rounding or a degenerate vertex); it stays free, clamped. A minimiser
// beyond a bound by ≤ bound_tolerance·range, or by ≤ zero_step_tolerance·range when it already
// sits there or while cycling (else two actuators trade the bound forever), is clamped too.
template <typename Scalar>
typename BasicBoxActiveSet<Scalar>::Step BasicBoxActiveSet<Scalar>::LongestStep(const Problem& p,
                                                                                Eigen::Index released,
                                                                                bool released_from_upper,
                                                                                bool cycling) const {
  const Vector &lower = p.lower, &upper = p.upper, &u = p.u;
  Step step;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (p.state[j] != BoundState::kFree) continue;
    const Scalar target = candidate_[j];
    step.clamped |= (target < lower[j]) | (target > upper[j]);
    const Scalar range = upper[j] - lower[j];
    const bool left_upper = j == released && released_from_upper, left_lower = j == released && !released_from_upper;
    const Scalar upper_slack =
        (cycling || u[j] == upper[j] ? options_.zero_step_tolerance : options_.bound_tolerance) * range;
    const Scalar lower_slack =
        (cycling || u[j] == lower[j] ? options_.zero_step_tolerance : options_.bound_tolerance) * range;
    if (target > upper[j] + upper_slack && !left_upper && (upper[j] - u[j]) < step.length * (target - u[j])) {
      step.length = (upper[j] - u[j]) / (target - u[j]);
      step.blocking = j;
      step.blocking_at_upper = true;
    } else if (target < lower[j] - lower_slack && !left_lower && (lower[j] - u[j]) > step.length * (target - u[j])) {
      step.length = (lower[j] - u[j]) / (target - u[j]);
      step.blocking = j;
      step.blocking_at_upper = false;
    }
  }
  return step;
}

// The cold start's working-set guess: every actuator whose unconstrained minimiser lies beyond a
// bound (by more than bound_tolerance) is held at that bound, the others moved to their minimiser
// clamped into the box: a feasible point, from which the method goes on as from any other. Done
// once per Solve(), so its descent and termination are untouched; k violated bounds take one
// subproblem instead of k.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::HoldViolators(const Problem& p, int* iterations) {
  const Vector &lower = p.lower, &upper = p.upper;
  Vector& u = p.u;
  States& state = p.state;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (state[j] != BoundState::kFree) continue;
    const Scalar range = upper[j] - lower[j];
    if (candidate_[j] > upper[j] + options_.bound_tolerance * range) {
      u[j] = upper[j];
      state[j] = BoundState::kAtUpper;
      ++*iterations;
    } else if (candidate_[j] < lower[j] - options_.bound_tolerance * range) {
      u[j] = lower[j];
      state[j] = BoundState::kAtLower;
      ++*iterations;
    } else {
      u[j] = std::clamp(candidate_[j], lower[j], upper[j]);
    }
  }
}

// Moves the free actuators `step` of the way to the minimiser; the blocking one joins the held.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::TakeStep(const Problem& p, const Step& step) {
  const Vector &lower = p.lower, &upper = p.upper;
  Vector& u = p.u;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (p.state[j] == BoundState::kFree) {
      u[j] = std::clamp(u[j] + step.length * (candidate_[j] - u[j]), lower[j], upper[j]);
    }
  }
  const Eigen::Index blocking = step.blocking;
  u[blocking] = step.blocking_at_upper ? upper[blocking] : lower[blocking];
  p.state[blocking] = step.blocking_at_upper ? BoundState::kAtUpper : BoundState::kAtLower;
}

// MIN-NORM from an infeasible start (stage 1 meets τ only to ~1e-10): whether the free columns
// cannot produce r, the least-squares miss e beyond inconsistency_tolerance of the reach.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::MissesDemand(const Problem& p) const {
  const Scalar reach = TermsOfResidual(p.tau, p.u);
  return column_qr_.inconsistency().template lpNorm<Eigen::Infinity>() > options_.inconsistency_tolerance * reach;
}

// The bound to drop when MIN-NORM misses τ: the one whose actuator, moved inward, reduces the
// miss e (the limit γ → ∞ of the WLS multipliers, g_j ≈ −γ b_jᵀe): b⊥ᵀe > 0 at u̲, < 0 at ū, b⊥
// the column outside the free range (b_jᵀe itself drowns in e's rounding along that range when
// b_j nearly lies in it, cond(B) 1e8). −1: none, the caller sees the miss.
template <typename Scalar>
Eigen::Index BasicBoxActiveSet<Scalar>::ReleaseTowardsMiss(const Problem& p) {
  const AxisVector& miss = column_qr_.inconsistency();
  const Scalar miss_norm = miss.norm();
  Eigen::Index release = -1;
  Scalar best = 0.0;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (!internal::Held(p.state[j])) continue;
    column_outside_ = p.B.col(j);
    column_qr_.RemoveRange(column_outside_);
    const Scalar outside = column_outside_.norm(), size = p.B.col(j).norm();
    if (!(outside > options_.inconsistency_cosine * size)) continue;  // adds no direction
    const Scalar push = column_outside_.dot(miss) / (outside * miss_norm);
    const Scalar inward = p.state[j] == BoundState::kAtLower ? push : -push;
    if (inward > options_.inconsistency_alignment && inward * outside / size > best) {
      best = inward * outside / size;
      release = j;
    }
  }
  return release;
}

// With nothing to release, a free actuator the zero-step rule clamped onto its bound (beyond it
// by more than bound_tolerance) left the others at the minimiser for its unclamped value: it is
// held and the subproblem solved again. The one released last moves outward by rounding only;
// beyond the zero-step slack its multiplier's sign was wrong: held again (WLS; MIN-NORM keeps it
// free) and barred from release in this Solve(). True when some actuator was held.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::HoldClamped(const Problem& p, Eigen::Index released_at_step) {
  const Vector &lower = p.lower, &upper = p.upper, &u = p.u;
  States& state = p.state;
  bool held = false;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (state[j] != BoundState::kFree || !Mobile(p.d[j])) continue;
    const bool released_last = j == released_at_step;
    if (released_last && p.equality) continue;
    const Scalar slack =
        (released_last ? options_.zero_step_tolerance : options_.bound_tolerance) * (upper[j] - lower[j]);
    const bool beyond_upper = u[j] == upper[j] && candidate_[j] > upper[j] + slack;
    const bool beyond_lower = u[j] == lower[j] && candidate_[j] < lower[j] - slack;
    if (!beyond_upper && !beyond_lower) continue;
    state[j] = beyond_upper ? BoundState::kAtUpper : BoundState::kAtLower;
    held = true;
    if (released_last) barred_release_ = j;
  }
  return held;
}

// WLS at a KKT point: the effort polish where λ's rounding leaves the effort unresolved, then λ
// and g from the final u — unless they are what HeldMultipliers just took, to the bit: λ formed
// at this very u (from the subproblem's minimiser, none of it clamped, no polish since).
template <typename Scalar>
Status BasicBoxActiveSet<Scalar>::Finish(const Problem& p, bool clamped) {
  bool polished = false;
  if (options_.polish_effort && EffortUnresolved(p)) {
    polished = true;
    polish_start_u_ = p.u;
    polish_start_state_ = p.state;
    int changes = 0;
    if (PolishEffort(p, &changes) && MovedBeyondResolution(p.u, polish_start_u_, p.lower, p.upper)) {
      polish_changes_ = changes;  // reported apart from *iterations, the WLS method's
    } else {
      p.u = polish_start_u_;
      p.state = polish_start_state_;
    }
  }
  if (polished || clamped || !lambda_at_candidate_) RecoverMultipliers(p);
  return Status::kExact;
}

// MIN-NORM on τ' = Bû from the WLS answer û and its working set, by polish_: û is feasible for
// it, so the iterates keep Bu = τ' and move only along B's null space, to the least effort there
// (the WLS optimum). True when it ends at a KKT point that meets τ' to the rounding of Bu itself,
// n ε(‖τ'‖∞ + Σ‖b_j‖∞|u_j|) with a margin of 8 for the QR solve (MIN-NORM accepts a least-squares
// miss far above rounding, which would move τ_achieved).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::PolishEffort(const Problem& p, int* changes) {
  polish_tau_.setZero();
  internal::SubtractProduct(p.B, p.u, polish_tau_.data());
  polish_tau_ = -polish_tau_;
  // The polish starts from nothing of its own (no factor) and this Solve()'s resumed state; its
  // anti-cycling memory and factorizations are this solver's.
  BasicBoxActiveSet& polish = *polish_;
  polish.factor_.valid = false;
  polish.ResumeReleased(-1, resume_released_from_upper_, false);
  const long factorizations = polish.factorizations_;
  const Status status =
      polish.Solve(p.B, polish_tau_, p.lower, p.upper, p.preferred, p.d, no_demand_weight_, p.u, p.state, changes,
                   adoptions_);  // the same B and d while this solver's problem stays
  factorizations_ += polish.factorizations_ - factorizations;
  last_released_ = polish.last_released_;
  last_released_from_upper_ = polish.last_released_from_upper_;
  last_cycled_ = polish.last_cycled_;
  if (factor_.by_qr) factor_.valid = factor_.by_qr = false;  // a polish refactors S's square root
  if (status != Status::kExact) return false;
  const Scalar rounding = 8 * static_cast<Scalar>(p.B.cols()) * std::numeric_limits<Scalar>::epsilon() *
                          TermsOfResidual(polish_tau_, p.u);
  residual_ = polish_tau_;
  internal::SubtractProduct(p.B, p.u, residual_.data());
  return residual_.template lpNorm<Eigen::Infinity>() <= rounding;
}

// Whether some actuator moved by more than effort_resolution of its range between `from` and
// `to`: a polish that moves none changed nothing it was run for, and may have moved an
// actuator off its bound by rounding (then free there, where WLS holds it with a multiplier).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::MovedBeyondResolution(const Vector& to, const Vector& from, const Vector& lower,
                                                      const Vector& upper) const {
  for (Eigen::Index j = 0; j < to.size(); ++j) {
    if (std::abs(to[j] - from[j]) > options_.effort_resolution * (upper[j] - lower[j])) return true;
  }
  return false;
}

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RemoveFreeRange(AxisVector& direction) const { column_qr_.RemoveRange(direction); }

template class BasicBoxActiveSet<double>;
template class BasicBoxActiveSet<float>;

}  // namespace ftalloc
