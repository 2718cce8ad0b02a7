#include "ftalloc/box_active_set.h"

#include <array>
#include <cstdint>

#include "small_kernels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc {
namespace {

// An inverse weight below the smallest normal Scalar counts as 0 (the actuator stays at u_p):
// 1/d would overflow to ∞ and p_u/d give ∞/∞.
template <typename Scalar>
bool Mobile(Scalar inverse_weight) { return inverse_weight >= std::numeric_limits<Scalar>::min(); }

// The multiplier of the bound a held actuator sits at, from g = D(u − u_p) − Bᵀλ: g at u̲, −g
// at ū (≥ 0 at the optimum); 0 for the pinned.
template <typename Scalar>
Scalar Multiplier(BoundState state, Scalar g) {
  return state == BoundState::kAtLower ? g : state == BoundState::kAtUpper ? -g : Scalar(0);
}

// A 64-bit fingerprint of a working set (FNV-1a over the actuators' states).
std::uint64_t WorkingSetFingerprint(const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  std::uint64_t hash = 14695981039346656037ull;
  for (Eigen::Index j = 0; j < state.size(); ++j) {
    hash ^= static_cast<std::uint64_t>(state[j]) + 1;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::ResizeWorkspace(int axes, int actuators) {
  root_axes_ = std::sqrt(static_cast<Scalar>(axes));
  schur_.resize(axes, axes);
  primal_.resize(axes, axes);
  primal_rhs_.resize(axes);
  for (AxisVector* v : {&residual_, &projected_, &lambda_, &lambda_noise_, &column_outside_, &noise_direction_}) {
    v->resize(axes);
  }
  no_demand_weight_.setZero(axes);
  polish_tau_.resize(axes);
  polish_start_u_.resize(actuators);
  polish_start_state_.resize(actuators);
  kept_factor_c_.resize(axes);
  kept_factor_free_.setConstant(actuators, false);
  candidate_.resize(actuators);
  newton_.resize(actuators);
  column_size_.resize(actuators);
  gradient_.setZero(actuators);
  multiplier_scale_.setZero(actuators);
  column_qr_.Resize(axes, actuators);
  factor_B_.resize(axes, actuators);
  factor_d_.resize(actuators);
  actuator_weight_.resize(actuators);
  column_size_max_.resize(actuators);
  factor_c_.resize(axes);
  factor_free_.setConstant(actuators, false);  // read by SolveSubproblem's pass even before a factor exists
  factor_cache_.Clear();
  factor_problem_set_ = false;
  factor_valid_ = false;
}

template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveSubproblem(const Matrix& B, const Vector& tau, const Vector& lower,
                                   const Vector& upper, const Vector& preferred, const Vector& d,
                                   const Vector& c, const Vector& u,
                                   const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, bool equality) {
  const Eigen::Index n = B.cols();
  // S depends only on B, d, c and the free set: refactor only when the free set changed (Solve()
  // has compared B, d and c with what the factor was built from; a warm start on a fixed B
  // re-solves with the factor it has).
  // One pass over the working set: whether the factor is of this free set, the free set as a
  // mask (bit j: actuator j free; WlsFactorCache's key) and the mobile free actuators.
  bool same_factor = factor_valid_;
  std::uint64_t free_set = 0;
  Eigen::Index free_count = 0;
  bool immobile_free = false;  // some free actuator is immobile (a constant at u_p)
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool free = state[j] == BoundState::kFree;
    same_factor &= factor_free_[j] == free;
    if (j < 64) free_set |= std::uint64_t{free} << j;
    const bool mobile = Mobile(d[j]);
    immobile_free |= free & !mobile;
    if (!free || !mobile) continue;
    if (free_count < kMaxAxes) free_index_[free_count] = static_cast<int>(j);
    ++free_count;
  }
  // Few free actuators (|F| ≤ m): the primal (D_F + B_FᵀΓB_F) u_F = D_F u_p,F + B_FᵀΓ(τ − B_X u_X),
  // smaller and free of u_p + D⁻¹Bᵀλ's cancellation when λ is huge; otherwise the m×m S. F counts
  // mobile actuators only: an immobile one (d below the smallest normal) stays at u_p and would
  // make S singular where Γ⁻¹ is tiny (float).
  bool primal = !equality && free_count <= B.rows();
  bool primal_ill_conditioned = false;  // factored, but the Schur form may do better
  if (same_factor) primal = factor_primal_;  // the system the kept factor is of
  bool cacheable = false;
  if (!same_factor) {
    for (Eigen::Index j = 0; j < n; ++j) factor_free_[j] = state[j] == BoundState::kFree;
    factor_valid_ = false;
    // WLS: this free set's factor may be kept from earlier (WlsFactorCache).
    cacheable = !equality && options_.cache_factors && WlsFactorCache<Scalar>::IsCacheable(n);
    const typename WlsFactorCache<Scalar>::Factor* kept = cacheable ? factor_cache_.Find(free_set) : nullptr;
    if (kept != nullptr) {
      primal = kept->primal;
      factor_ = &kept->cholesky;  // used where it is kept: not copied
      factor_primal_ = primal;
      schur_by_qr_ = false;
      refine_ = kept->refine;
      rank_ = kept->rank;
      cancellation_gain_ = kept->cancellation_gain;
      schur_diagonal_max_ = kept->schur_diagonal_max;
      factor_valid_ = true;
    }
  }
  if (!factor_valid_) {
    ++factorizations_;
    if (primal) {
      primal_.resize(free_count, free_count);
      for (Eigen::Index a = 0; a < free_count; ++a) {
        for (Eigen::Index b = 0; b <= a; ++b) {
          primal_(a, b) = internal::WeightedColumnDot(B, free_index_[a], free_index_[b], c.data());  // b_aᵀΓb_b
        }
        primal_(a, a) += Effort(Scalar(1), d, free_index_[a]);  // D_a
      }
      primal_llt_.compute(primal_);
      // Numerically indefinite (D_F ≪ B_FᵀΓB_F, B_F rank-deficient), or ill-conditioned ((max L_ii /
      // min L_ii)² above refine_condition, which leaves twin fins split by ε·cond(H_FF)): the Schur
      // form, whose u_F = u_p + D_F B_Fᵀλ commands parallel columns of equal weight alike.
      const auto primal_diagonal = primal_llt_.matrixLLT().diagonal().cwiseAbs();
      primal = primal_llt_.info() == Eigen::Success;
      primal_ill_conditioned =
          primal && free_count > 0 &&
          primal_diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * primal_diagonal.minCoeff();
      primal = primal && !primal_ill_conditioned;
      rank_ = static_cast<int>(free_count);
    }
    factor_primal_ = primal;
    schur_by_qr_ = false;
    refine_ = false;
    if (equality) {
      // MIN-NORM: an orthogonal factorization of diag(√d_F)B_Fᵀ, not S (which squares cond(B_F)).
      rank_ = column_qr_.Factor(B, d, factor_free_, options_.equality_rank_tolerance);
    } else if (!primal) {
      // S = Γ⁻¹ + Σ_{j∈F} d_j b_j b_jᵀ (lower triangle).
      schur_.setZero();
      schur_.diagonal() = c;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (factor_free_[j] && Mobile(d[j])) AddSymmetricRankOne(schur_, B.data() + j * B.rows(), d[j]);
      }
      cancellation_gain_ = 0;  // max over F of d_j‖b_j‖₁ (RefineFreeCommands' screen)
      for (Eigen::Index j = 0; j < n && options_.refine_free_commands; ++j) {
        if (!factor_free_[j] || !Mobile(d[j])) continue;
        const Scalar* column = B.data() + j * B.rows();
        Scalar size = 0;
        for (Eigen::Index i = 0; i < B.rows(); ++i) size += std::abs(column[i]);
        column_size_[j] = size;
        cancellation_gain_ = std::max(cancellation_gain_, d[j] * size);
      }
      // S = Γ⁻¹ + B_F D_F B_Fᵀ is positive definite, but when Γ⁻¹ is below the rounding of a
      // rank-deficient B_F D_F B_Fᵀ (huge γ or inverse weights, float) Cholesky can fail, and
      // where it succeeds one solve is accurate only to ε·cond(S).
      schur_diagonal_max_ = schur_.diagonal().maxCoeff();
      llt_.compute(schur_);
      const bool schur_factored = llt_.info() == Eigen::Success;
      // (max L_ii / min L_ii)² ≤ cond(S): a cheap lower estimate, within a small factor for m ≤ 6.
      const auto diagonal = llt_.matrixLLT().diagonal().cwiseAbs();
      refine_ = schur_factored && diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * diagonal.minCoeff();
      rank_ = static_cast<int>(schur_.rows());
      // Refinement contracts the error where ε·cond(S) ≤ 1e-2; beyond that, or where Cholesky
      // failed, S's square root A = [diag(√d_F)B_Fᵀ; diag(√c)] is factored by column-pivoted QR
      // (cond(A) = √cond(S)). Dropping S's small eigenvalues instead loses free-actuator directions
      // in float (data/regressions/wls_f32_free_actuator_direction_dropped_by_schur_eigen_fallback.json);
      // the ill-conditioned primal system would split twin fins (u_F = u_p + D_F B_Fᵀλ does not).
      const Scalar schur_condition = Eigen::numext::abs2(diagonal.maxCoeff() / diagonal.minCoeff());
      schur_by_qr_ = !schur_factored || !(schur_condition * std::numeric_limits<Scalar>::epsilon() <= Scalar(1e-2));
      if (schur_by_qr_) {
        refine_ = false;
        rank_ = column_qr_.Factor(B, d, factor_free_, options_.equality_rank_tolerance, &c);
      }
    }
    // Kept for the next time this free set comes up (not the QR of S's square root: rare, and
    // column_qr_ is shared with MIN-NORM).
    if (cacheable && !schur_by_qr_) {
      typename WlsFactorCache<Scalar>::Factor& slot = factor_cache_.Add(free_set);
      slot.primal = primal;
      slot.cholesky = primal ? primal_llt_ : llt_;  // a copy: factor_ stays on the solver's own
      slot.refine = refine_;
      slot.rank = rank_;
      slot.cancellation_gain = cancellation_gain_;
      slot.schur_diagonal_max = schur_diagonal_max_;
    }
    factor_ = primal ? &primal_llt_ : &llt_;
    factor_valid_ = true;
  }
  candidate_ = u;
  lambda_at_candidate_ = false;
  if (primal) {
    // r_X = τ − B_X u_X (X: the held actuators and the immobile free ones, at u_p);
    // u_F = H_FF⁻¹ (D_F u_p,F + B_FᵀΓ r_X); λ = Γ(τ − B u).
    for (Eigen::Index j = 0; j < n && immobile_free; ++j) {
      if (state[j] == BoundState::kFree && !Mobile(d[j])) candidate_[j] = preferred[j];
    }
    residual_ = tau;
    internal::SubtractProductOf(
        B, [&](Eigen::Index j) { return state[j] == BoundState::kFree && Mobile(d[j]) ? Scalar(0) : candidate_[j]; },
        residual_.data());
    ApplyDemandWeight(residual_, c, projected_);  // Γ r_X
    primal_rhs_.resize(free_count);
    for (Eigen::Index a = 0; a < free_count; ++a) {
      primal_rhs_[a] = Effort(preferred[free_index_[a]], d, free_index_[a]) + internal::ColumnDot(B, free_index_[a], projected_.data());
    }
    internal::CholeskySolveInPlace(*factor_, primal_rhs_.data());
    for (Eigen::Index a = 0; a < free_count; ++a) candidate_[free_index_[a]] = primal_rhs_[a];
    residual_ = tau;
    internal::SubtractProduct(B, candidate_, residual_.data());
    ApplyDemandWeight(residual_, c, lambda_);
    lambda_source_ = LambdaSource::kFormedFromU;
    lambda_at_candidate_ = true;
    return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
  }
  // r = τ − B_X u_X − B_F u_p,F
  residual_ = tau;
  internal::SubtractProductOf(
      B, [&](Eigen::Index j) { return state[j] == BoundState::kFree ? preferred[j] : u[j]; }, residual_.data());
  if (equality || schur_by_qr_) {
    // u_F = u_p,F + the column QR's minimum-norm step: MIN-NORM's, which produces r (λ from the
    // same factors); WLS's, D_F^-½ z_F from S's square root, after which λ = Γ(τ − Bu) is formed
    // from that u (the QR's own λ is the minimum-norm one where the rank test cut a direction
    // of Γ⁻¹ alone, which is where λ = Γe is largest).
    for (Eigen::Index j = 0; j < n; ++j) {
      if (state[j] == BoundState::kFree) candidate_[j] = 0.0;
    }
    column_qr_.Solve(residual_, candidate_, lambda_);
    for (Eigen::Index j = 0; j < n; ++j) {
      if (state[j] == BoundState::kFree) candidate_[j] += preferred[j];
    }
    if (equality) return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
    residual_ = tau;
    internal::SubtractProduct(B, candidate_, residual_.data());
    ApplyDemandWeight(residual_, c, lambda_);
    lambda_source_ = LambdaSource::kFormedFromU;
    lambda_at_candidate_ = true;
    return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
  }
  lambda_source_ = LambdaSource::kSolved;
  lambda_ = residual_;
  lambda_factor_ = factor_;
  lambda_schur_diagonal_max_ = schur_diagonal_max_;
  internal::CholeskySolveInPlace(*factor_, lambda_.data());
  for (Eigen::Index j = 0; j < n; ++j) {
    if (state[j] == BoundState::kFree) {
      candidate_[j] = preferred[j] + (Mobile(d[j]) ? d[j] * internal::ColumnDot(B, j, lambda_.data()) : Scalar(0));
    }
  }
  if (refine_) {
    lambda_source_ = LambdaSource::kFormedFromU;  // until it converges
    // Iterative refinement of Sλ = r, residual through the primal: ρ = (τ − Bu) − Γ⁻¹λ, what
    // leaves g_F = B_Fᵀ(λ − Γ(τ − Bu)) non-zero (cond(S) 1e12 leaves it at 1e-5 of H_FF·range).
    // Each step contracts the error by ~ε_mach·cond(S): up to kRefinementSteps, until rounding.
    for (int step = 0; step < kRefinementSteps; ++step) {
      projected_ = tau;
      internal::SubtractProduct(B, candidate_, projected_.data());
      projected_ -= c.cwiseProduct(lambda_);
      internal::CholeskySolveInPlace(*factor_, projected_.data());
      lambda_ += projected_;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (state[j] == BoundState::kFree && Mobile(d[j])) {
          candidate_[j] += d[j] * internal::ColumnDot(B, j, projected_.data());
        }
      }
      if (projected_.template lpNorm<Eigen::Infinity>() <= 4.0 * std::numeric_limits<Scalar>::epsilon() *
                                                     lambda_.template lpNorm<Eigen::Infinity>()) {
        lambda_source_ = LambdaSource::kRefined;
        break;  // converged to rounding
      }
    }
  }
  if (options_.refine_free_commands) RefineFreeCommands(B, tau, lower, upper, preferred, d, c, state);
  return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
}

// u_F = u_p,F + D_F⁻¹B_Fᵀλ sums terms of size d_j|b_j|ᵀ|λ|; for a huge λ (τ far out of reach) they
// cancel to a small u_j that keeps their rounding ε·d_j|b_j|ᵀ|λ|, which the gradient multiplies by
// γ|b|². Refining λ cannot remove it (u and λ move together); one Newton step can: g_F formed from
// u, δu_F = −H_FF⁻¹g_F, H_FF⁻¹ = D_F⁻¹ − D_F⁻¹B_FᵀS⁻¹B_F D_F⁻¹ (Woodbury, S's factor). Run only past
// kCancellationBits = 16 bits of u_j's range: below, u_F is within 2¹⁶ε = 1.5e-11 of it (double).
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RefineFreeCommands(const Matrix& B, const Vector& tau, const Vector& lower,
                                                   const Vector& upper, const Vector& preferred, const Vector& d,
                                                   const Vector& c,
                                                   const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  const Eigen::Index m = B.rows();
  Scalar lambda_size = 0;
  for (Eigen::Index i = 0; i < m; ++i) lambda_size = std::max(lambda_size, std::abs(lambda_[i]));
  constexpr Scalar kCancellation = Scalar(1ull << kCancellationBits);
  // A screen over the whole free set first (d_j|b_j|ᵀ|λ| ≤ cancellation_gain_·‖λ‖∞, ranges ≥
  // smallest_range_), then actuator by actuator.
  if (!(cancellation_gain_ * lambda_size > kCancellation * smallest_range_)) return;
  bool cancels = false;
  for (Eigen::Index j = 0; j < B.cols() && !cancels; ++j) {
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    cancels = d[j] * column_size_[j] * lambda_size > kCancellation * (upper[j] - lower[j]);
  }
  if (!cancels) return;
  // Γ(τ − Bu) at the current u, then D_F⁻¹g_F = (u_F − u_p,F) − D_F⁻¹B_FᵀΓ(τ − Bu).
  projected_ = tau;
  internal::SubtractProduct(B, candidate_, projected_.data());
  ApplyDemandWeight(projected_, c, projected_);
  residual_.setZero();  // B_F D_F⁻¹ g_F
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    newton_[j] = 0.0;
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    newton_[j] = (candidate_[j] - preferred[j]) - d[j] * internal::ColumnDot(B, j, projected_.data());
    const Scalar* column = B.data() + j * m;
    for (Eigen::Index i = 0; i < m; ++i) residual_[i] += newton_[j] * column[i];
  }
  internal::CholeskySolveInPlace(*factor_, residual_.data());  // S⁻¹B_F D_F⁻¹ g_F
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    candidate_[j] -= newton_[j] - d[j] * internal::ColumnDot(B, j, residual_.data());
  }
}

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::HeldMultipliers(const Matrix& B, const Vector& preferred, const Vector& d,
                                                const Vector& u,
                                                const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state,
                                                bool* any_negative) {
  bool negative = false;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    multiplier_scale_[j] = 0.0;
    if (state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = internal::ColumnDot(B, j, lambda_.data());  // b_jᵀλ
    const Scalar offset = u[j] - preferred[j];
    Scalar g;
    Scalar scale = std::abs(pull);
    if (Mobile(d[j])) {
      const Scalar effort = Effort(offset, d, j);  // D_j(u_j − u_p,j)
      g = effort - pull;
      if (std::abs(effort) <= std::numeric_limits<Scalar>::max()) scale += std::abs(effort);  // finite
    } else {
      g = offset == 0.0 ? -pull : std::copysign(std::numeric_limits<Scalar>::infinity(), offset);
    }
    multiplier_scale_[j] = scale;
    gradient_[j] = g;
    negative |= Multiplier(state[j], g) < 0.0;
  }
  *any_negative = *any_negative || negative;
}

// λ = S⁻¹r with S = Γ⁻¹ + B_F D_F B_Fᵀ and r = τ − B_X u_X − B_F u_p,F: by Woodbury the same λ
// as Γ(τ − Bu) at the subproblem's minimiser, without the cancellation in τ − Bu. Leaves S's
// Cholesky factor in llt_ (free on the primal path, whose factor is factor_: primal_llt_ or
// a kept one; the next change of the free set refactors). False when Cholesky fails (S numerically singular).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveSchurMultiplier(const Matrix& B, const Vector& tau, const Vector& preferred,
                                                     const Vector& d, const Vector& c, const Vector& u,
                                                     const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  schur_.setZero();
  schur_.diagonal() = c;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kFree) AddSymmetricRankOne(schur_, B.data() + j * B.rows(), d[j]);
  }
  projected_ = tau;  // r (residual_ keeps τ − Bu, the demand miss, should this fail)
  internal::SubtractProductOf(
      B, [&](Eigen::Index j) { return state[j] == BoundState::kFree ? preferred[j] : u[j]; }, projected_.data());
  llt_.compute(schur_);
  if (llt_.info() != Eigen::Success) return false;
  // Unrefined, so only where one solve is accurate (the Schur path's refinement criterion).
  const auto diagonal = llt_.matrixLLT().diagonal().cwiseAbs();
  if (diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * diagonal.minCoeff()) return false;
  lambda_ = projected_;
  lambda_factor_ = &llt_;
  lambda_schur_diagonal_max_ = schur_.diagonal().maxCoeff();
  internal::CholeskySolveInPlace(llt_, lambda_.data());
  lambda_source_ = LambdaSource::kSolved;
  lambda_at_candidate_ = false;
  return internal::AllFinite(lambda_);
}

// The held actuator whose multiplier is the most negative beyond its rounding, or −1 (releasing
// on rounding moves u_j outward, blocks at once and cycles). Rounding: multiplier_tolerance of
// its own two terms (not of the largest over all actuators, which hides light actuators when
// weights spread over 1e4) and, WLS, λ's: |b_j|ᵀ|Γ|·ρ when λ = Γ(τ − Bu) is formed from u
// (large at Γ ~ 1e12), far less when solved from Sλ = r (SolvedMultiplierNoise).
template <typename Scalar>
Eigen::Index BasicBoxActiveSet<Scalar>::MostNegativeMultiplier(const Matrix& B, const Vector& tau, const Vector& c,
                                                              const Vector& u,
                                                              const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state,
                                                              bool equality) {
  const Eigen::Index n = B.cols();
  const Scalar rounding = equality ? Scalar(0) : DemandRounding(tau, u);
  Scalar most_negative = 0.0;
  Eigen::Index release = -1;
  for (Eigen::Index j = 0; j < n; ++j) {
    if ((state[j] != BoundState::kAtLower && state[j] != BoundState::kAtUpper) || j == barred_release_) continue;
    Scalar multiplier = Multiplier(state[j], gradient_[j]) + options_.multiplier_tolerance * multiplier_scale_[j];
    if (!equality && multiplier < most_negative) multiplier += MultiplierNoise(B, c, j, rounding);  // beyond the noise only
    if (multiplier < most_negative) {
      most_negative = multiplier;
      release = j;
    }
  }
  return release;
}

// ‖τ‖∞ + Σ_j ‖b_j‖∞ |u_j|: the size of the terms of τ − Bu, which its rounding is a multiple of
// (‖b_j‖∞ formed with the problem: column_size_max_).
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::TermsOfResidual(const Vector& tau, const Vector& u) const {
  Scalar terms = tau.template lpNorm<Eigen::Infinity>();
  for (Eigen::Index j = 0; j < u.size(); ++j) terms += column_size_max_[j] * std::abs(u[j]);
  return terms;
}

template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::DemandRounding(const Vector& tau, const Vector& u) {
  const Scalar rounding = 4 * std::numeric_limits<Scalar>::epsilon() * TermsOfResidual(tau, u);
  lambda_noise_ = demand_weight_ * rounding;  // Γ·rounding (Γ = 1/c, formed with the problem)
  return rounding;
}

template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::MultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar rounding) {
  return lambda_source_ == LambdaSource::kFormedFromU ? B.col(j).cwiseAbs().dot(lambda_noise_)
                                                      : SolvedMultiplierNoise(B, c, j, rounding);
}

// Whether λ's rounding can move an actuator along B's null space by more than
// effort_resolution of its range: a free actuator j is stationary only to d_j × the rounding
// of b_jᵀλ, and a held one whose multiplier is within that rounding may belong free.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::EffortUnresolved(const Matrix& B, const Vector& tau, const Vector& lower,
                                                 const Vector& upper, const Vector& d, const Vector& c,
                                                 const Vector& u,
                                                 const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  // A screen over all actuators at once, from bounds that need no per-column work: |B_ij| ≤ β, so
  // the rounding of τ − Bu is ≤ 4ε(‖τ‖∞ + β‖u‖₁), ‖b_j‖ ≤ √m β, |b_j|ᵀ|Γ| ≤ β Σ 1/c (screen_),
  // ‖u‖₁ ≤ box_size_, ‖λ‖₂ ≤ ‖λ‖₁. Looser only sends more solves to the exact test below, and
  // these are known early, off the cycle's dependency chain.
  Scalar tau_size = 0;  // ‖τ‖∞
  for (Eigen::Index i = 0; i < tau.size(); ++i) tau_size = std::max(tau_size, std::abs(tau[i]));
  const Scalar epsilon = std::numeric_limits<Scalar>::epsilon();
  const Scalar rounding_bound = 4 * epsilon * (tau_size + screen_.largest_entry * box_size_);
  Scalar noise_bound = screen_.largest_entry * rounding_bound * screen_.demand_weight_sum;
  if (lambda_source_ != LambdaSource::kFormedFromU) {
    // SolvedMultiplierNoiseThrough(1/min c, …) · √m β for a unit column, with ‖λ‖₂ ≤ ‖λ‖₁ and
    // ‖Γ⁻¹λ‖₂ ≤ ‖Γ⁻¹λ‖₁.
    Scalar lambda_sum = 0, penalty_sum = 0;
    for (Eigen::Index i = 0; i < B.rows(); ++i) {
      lambda_sum += std::abs(lambda_[i]);
      penalty_sum += std::abs(c[i] * lambda_[i]);
    }
    noise_bound = SolvedMultiplierNoiseFrom(screen_.largest_demand_weight, Scalar(1), lambda_sum, penalty_sum,
                                            rounding_bound) *
                  root_axes_ * screen_.largest_entry;
  }
  // Some actuator that can move would move by more than effort_resolution of its range:
  // noise_bound·d_j > effort_resolution·(ū_j − u̲_j) — at most the largest d_j over the
  // smallest range (this Solve()'s), so mostly none need be looked at.
  if (!(noise_bound * screen_.largest_inverse_weight > options_.effort_resolution * smallest_range_)) return false;
  bool any_mobile = false;
  for (Eigen::Index j = 0; j < B.cols() && !any_mobile; ++j) {
    any_mobile = state[j] != BoundState::kPinned && Mobile(d[j]) &&
                 noise_bound * d[j] > options_.effort_resolution * (upper[j] - lower[j]);
  }
  if (!any_mobile) return false;
  const Scalar rounding = DemandRounding(tau, u);
  // S ⪰ Γ⁻¹ = diag(c), so ‖S⁻¹b_j‖ ≤ ‖b_j‖ / min c: a bound that spares most actuators the solve
  // (SolvedMultiplierNoise is linear in ‖S⁻¹b_j‖ and ‖b_j‖: its value at ‖b_j‖ = 1 scales).
  const bool solved = lambda_source_ != LambdaSource::kFormedFromU;
  const Scalar unit_bound =
      solved ? SolvedMultiplierNoiseThrough(screen_.largest_demand_weight, B, c, -1, rounding) : Scalar(0);
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kPinned || !Mobile(d[j])) continue;
    // A free actuator's command is as accurate as the subproblem's solve: λ's rounding reaches it
    // only through the QR of S's square root, whose z carries λ's scale where τ is far out of
    // reach (u_F = u_p + D_F^-½ z_F cancels it); Cholesky of S (refined) or of a well-conditioned
    // primal system is accurate whatever λ's formation rounding.
    if (state[j] == BoundState::kFree && !schur_by_qr_) continue;
    const Scalar allowed = options_.effort_resolution * (upper[j] - lower[j]);
    if (solved && !(unit_bound * B.col(j).norm() * d[j] > allowed)) continue;
    const Scalar noise = MultiplierNoise(B, c, j, rounding);
    if (!(noise * d[j] > allowed)) continue;
    if (state[j] == BoundState::kFree ||
        Multiplier(state[j], gradient_[j]) <= options_.multiplier_tolerance * multiplier_scale_[j] + noise) {
      return true;
    }
  }
  return false;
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

// The polish's MIN-NORM factors only column_qr_ (and rewrites the description of the factor
// kept): S's Cholesky factor or the primal one survives it, and a warm start that re-solves the
// same WLS subproblem next cycle need not refactor — unless the WLS factor was itself the QR of
// S's square root, in column_qr_.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::KeepWlsFactor() {
  kept_factor_valid_ = factor_valid_ && !schur_by_qr_;
  kept_factor_ = factor_;
  kept_factor_c_ = factor_c_;
  kept_factor_problem_key_ = factor_problem_key_;
  kept_factor_free_ = factor_free_;
  kept_factor_primal_ = factor_primal_;
  kept_refine_ = refine_;
  kept_rank_ = rank_;
  kept_schur_diagonal_max_ = schur_diagonal_max_;
}

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RestoreWlsFactor() {
  factor_valid_ = kept_factor_valid_;
  factor_ = kept_factor_;
  factor_c_ = kept_factor_c_;
  factor_problem_key_ = kept_factor_problem_key_;
  factor_free_ = kept_factor_free_;
  factor_primal_ = kept_factor_primal_;
  schur_by_qr_ = false;
  refine_ = kept_refine_;
  rank_ = kept_rank_;
  schur_diagonal_max_ = kept_schur_diagonal_max_;
}

// MIN-NORM on τ' = Bû from the WLS answer û and its working set (polish_effort): û is feasible
// for it, so the iterates keep Bu = τ' and only move along B's null space, to the least effort
// there — the point the WLS optimum is. Not kExact (max-iterations, a failure, τ' missed beyond
// rounding): the caller keeps û.
template <typename Scalar>
Status BasicBoxActiveSet<Scalar>::PolishEffort(const Matrix& B, const Vector& lower, const Vector& upper,
                                               const Vector& preferred, const Vector& d, Vector& u,
                                               Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* changes) {
  polish_tau_.setZero();
  internal::SubtractProduct(B, u, polish_tau_.data());
  polish_tau_ = -polish_tau_;
  const Status status = Solve(B, polish_tau_, lower, upper, preferred, d, no_demand_weight_, u, state, changes);
  if (status != Status::kExact) return status;
  // MIN-NORM accepts a least-squares iterate that misses τ' by its inconsistency_tolerance (a
  // share of the reach far above rounding): that would move τ_achieved, not only the effort.
  // Kept only within the rounding of B u itself, n ε(‖τ'‖∞ + Σ‖b_j‖∞|u_j|) (with a margin of 8
  // for the QR solve behind u).
  const Scalar rounding =
      8 * static_cast<Scalar>(B.cols()) * std::numeric_limits<Scalar>::epsilon() * TermsOfResidual(polish_tau_, u);
  residual_ = polish_tau_;
  internal::SubtractProduct(B, u, residual_.data());
  return residual_.template lpNorm<Eigen::Infinity>() <= rounding ? Status::kExact : Status::kBestEffort;
}

// The rounding in b_jᵀλ when λ was solved from Sλ = r (not formed from u), through S⁻¹ from
// r's rounding ‖δr‖₂ ≤ √m·ρ (ρ = 4ε(‖τ‖∞ + Σ‖b_k‖∞|u_k|), from the caller) and the solve's:
//  - one Cholesky solve, ‖δS‖₂ ≤ 4mε‖S‖, ‖S‖ ≤ m·max S_ii: |b_jᵀδλ| ≤ ‖S⁻¹b_j‖₂(√m ρ + 4mε‖S‖‖λ‖);
//  - refined: |b_jᵀδλ| ≤ ‖S⁻¹b_j‖₂(√m ρ + 4ε‖Γ⁻¹λ‖) + 4ε‖λ‖‖b_j‖ (the last correction left out).
// Where B_F D_F B_Fᵀ dominates Γ⁻¹ this is far below Γ·ρ, the noise of λ = Γ(τ − Bu).
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j,
                                                        Scalar residual_rounding) {
  noise_direction_ = B.col(j);
  internal::CholeskySolveInPlace(*lambda_factor_, noise_direction_.data());
  return SolvedMultiplierNoiseThrough(noise_direction_.norm(), B, c, j, residual_rounding);
}

// The same with ‖S⁻¹b_j‖₂ given (or a bound on it); j = −1: for a unit column.
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoiseThrough(Scalar inverse_column_norm, const Matrix& B,
                                                               const Vector& c, Eigen::Index j,
                                                               Scalar residual_rounding) const {
  const bool refined = lambda_source_ == LambdaSource::kRefined;
  const Scalar lambda_norm = lambda_.norm();
  const Scalar penalty = refined ? c.cwiseProduct(lambda_).norm() : Scalar(0);
  const Scalar column_norm = refined && j >= 0 ? B.col(j).norm() : Scalar(1);
  return SolvedMultiplierNoiseFrom(inverse_column_norm, column_norm, lambda_norm, penalty, residual_rounding);
}

// The same from the norms (or bounds on them): ‖b_j‖₂, ‖λ‖₂ and ‖Γ⁻¹λ‖₂ (the last two read
// only as the λ's source needs them).
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoiseFrom(Scalar inverse_column_norm, Scalar column_norm,
                                                            Scalar lambda_norm, Scalar penalty_norm,
                                                            Scalar residual_rounding) const {
  const Scalar m = static_cast<Scalar>(lambda_.size());
  const Scalar epsilon = std::numeric_limits<Scalar>::epsilon();
  if (lambda_source_ == LambdaSource::kRefined) {
    return inverse_column_norm * (root_axes_ * residual_rounding + 4 * epsilon * penalty_norm) +
           4 * epsilon * lambda_norm * column_norm;
  }
  // ‖S‖ ≤ m·max S_ii of the S λ was solved with (schur_ itself may hold another: a factor found
  // in factor_cache_ is used without assembling S again).
  const Scalar schur_norm = m * lambda_schur_diagonal_max_;
  return inverse_column_norm * (root_axes_ * residual_rounding + 4 * m * epsilon * schur_norm * lambda_norm);
}

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RemoveFreeRange(AxisVector& direction) const { column_qr_.RemoveRange(direction); }

template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RecoverMultipliers(const Matrix& B, const Vector& tau,
                                      const Vector& preferred, const Vector& d,
                                      const Vector& c, const Vector& u,
                                      const Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  // λ = Γ(τ − Bu) from the final u: exact for that u, whereas S⁻¹r carries S's conditioning
  // (up to γ|B|²) into λ; then g = D(u − u_p) − Bᵀλ.
  residual_ = tau;
  internal::SubtractProduct(B, u, residual_.data());
  ApplyDemandWeight(residual_, c, lambda_);
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = internal::ColumnDot(B, j, lambda_.data());
    const Scalar offset = u[j] - preferred[j];
    if (Mobile(d[j])) {
      gradient_[j] = Effort(offset, d, j) - pull;
    } else {
      gradient_[j] = offset == 0.0 ? -pull : std::copysign(std::numeric_limits<Scalar>::infinity(), offset);
    }
  }
}

template <typename Scalar>
Status BasicBoxActiveSet<Scalar>::Solve(const Matrix& B, const Vector& tau, const Vector& lower,
                           const Vector& upper, const Vector& preferred,
                           const Vector& d, const Vector& c, Vector& u,
                           Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations) {
  const Eigen::Index n = B.cols();
  smallest_range_ = std::numeric_limits<Scalar>::infinity();
  bool none_held = true;  // every actuator free or pinned: a cold start (see guess_working_set)
  Scalar box_size = 0;    // Σ_j max(|u̲_j|, |ū_j|) ≥ ‖u‖₁ for every u in the box
  // Project the start onto the (possibly new) bounds: a stale warm start stays usable.
  for (Eigen::Index j = 0; j < n; ++j) {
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
  barred_release_ = -1;
  const bool equality = c.maxCoeff() == 0.0;  // MIN-NORM: S may be singular
  // Every factor kept — the current one, and WLS's per free set (factor_cache_) — is of the B,
  // d and c it was built from: forgotten when they change. MIN-NORM (the effort polish among
  // others) leaves the WLS factors kept; RestoreWlsFactor() returns to them.
  const std::uint64_t problem_key = next_problem_key_;
  next_problem_key_ = 0;
  const bool named_same = problem_key != 0 && problem_key == factor_problem_key_ && factor_problem_set_;
  if (!named_same && !(factor_problem_set_ && internal::SameBytes(factor_B_, B) && internal::SameBytes(factor_d_, d) &&
                       internal::SameBytes(factor_c_, c))) {
    factor_problem_set_ = true;
    factor_B_ = B;
    factor_d_ = d;
    factor_c_ = c;
    factor_valid_ = false;
    if (!equality) {
      factor_cache_.Clear();
      screen_.largest_entry = B.cwiseAbs().maxCoeff();
      demand_weight_ = c.cwiseInverse();  // Γ
      screen_.demand_weight_sum = demand_weight_.sum();
      screen_.largest_demand_weight = Scalar(1) / c.minCoeff();
      screen_.largest_inverse_weight = d.maxCoeff();
    }
    if constexpr (std::is_same_v<Scalar, double>) {
      for (Eigen::Index j = 0; j < n; ++j) actuator_weight_[j] = Mobile(d[j]) ? Scalar(1) / d[j] : Scalar(0);  // D
    }
    for (Eigen::Index j = 0; j < n; ++j) column_size_max_[j] = B.col(j).template lpNorm<Eigen::Infinity>();
  }
  factor_problem_key_ = problem_key;
  const int max_iterations = options_.max_iterations > 0 ? options_.max_iterations : static_cast<int>(4 * n + 20);
  *iterations = 0;
  if (!equality) polish_changes_ = -1;
  // The actuator whose bound the last iteration dropped (or, resuming, the last Solve()'s).
  Eigen::Index released = resume_released_ >= 0 && resume_released_ < n && state[resume_released_] == BoundState::kFree
                              ? resume_released_
                              : -1;
  bool released_from_upper = resume_released_from_upper_;
  resume_released_ = -1;
  // Cycling: a working set met again (kCycleMemory fingerprints, watched after kCycleWatchAfter
  // changes), e.g. on a degenerate vertex where two bounds' multipliers are not unique. Once
  // seen, minimisers beyond a bound by ≤ zero_step_tolerance·range are clamped instead of
  // blocking; a working set met again after that ends the solve with max-iterations at once.
  std::array<std::uint64_t, kCycleMemory> seen{};
  int seen_count = 0;
  bool cycling = resume_cycling_;
  resume_cycling_ = false;
  // A cold WLS start (every actuator free): the first subproblem is the unconstrained optimum,
  // and the actuators it puts beyond their bounds are held there all at once (see below).
  bool guess_working_set = options_.hold_violators_at_start && !equality && released < 0 && !cycling && none_held;
  while (true) {
    last_released_ = released;
    last_released_from_upper_ = released_from_upper;
    if (*iterations >= kCycleWatchAfter) {
      const std::uint64_t fingerprint = WorkingSetFingerprint(state);
      bool repeated = false;
      for (int k = 0; k < std::min(seen_count, kCycleMemory) && !repeated; ++k) repeated = seen[k] == fingerprint;
      // Cycling on with the clamp: the rest of the cap would be spent the same way.
      if (repeated && cycling) return StoppedWithoutMultipliers();
      if (repeated) {
        cycling = true;
        seen_count = 0;  // watched again from here
      }
      seen[seen_count++ % kCycleMemory] = fingerprint;
    }
    last_cycled_ = cycling;
    if (!SolveSubproblem(B, tau, lower, upper, preferred, d, c, u, state, equality)) return Status::kNumericalFailure;
    // The largest step towards the subproblem's minimiser that stays in the box (eq. 47).
    // Anti-cycling: the actuator released last cannot block at the bound it left (an outward
    // minimiser after a negative multiplier is rounding or a degenerate vertex); it stays free,
    // clamped. A minimiser beyond a bound by ≤ bound_tolerance·range, or by ≤ zero_step_tolerance·
    // range when it already sits there (else two actuators trade the bound forever), is clamped too.
    Scalar step = 1.0;
    Eigen::Index blocking = -1;
    bool blocking_at_upper = false;
    bool clamped = false;  // some free minimiser lies outside the box (clamped onto it if none blocks)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (state[j] != BoundState::kFree) continue;
      const Scalar target = candidate_[j];
      clamped |= (target < lower[j]) | (target > upper[j]);
      const Scalar range = upper[j] - lower[j];
      const bool left_upper = j == released && released_from_upper, left_lower = j == released && !released_from_upper;
      const Scalar upper_slack =
          (cycling || u[j] == upper[j] ? options_.zero_step_tolerance : options_.bound_tolerance) * range;
      const Scalar lower_slack =
          (cycling || u[j] == lower[j] ? options_.zero_step_tolerance : options_.bound_tolerance) * range;
      if (target > upper[j] + upper_slack && !left_upper && (upper[j] - u[j]) < step * (target - u[j])) {
        step = (upper[j] - u[j]) / (target - u[j]);
        blocking = j;
        blocking_at_upper = true;
      } else if (target < lower[j] - lower_slack && !left_lower && (lower[j] - u[j]) > step * (target - u[j])) {
        step = (lower[j] - u[j]) / (target - u[j]);
        blocking = j;
        blocking_at_upper = false;
      }
    }
    if (blocking >= 0 && guess_working_set) {
      // The cold start's working-set guess: every actuator whose unconstrained minimiser lies
      // beyond a bound (by more than the block test's slack) is held at that bound, the others
      // moved to their minimiser clamped into the box. WLS has no constraint but the box, so
      // that point is feasible and the primal method goes on from it as from any other; it is
      // done once per Solve(), so the method's descent (and so its termination) is untouched.
      // Where the unconstrained optimum violates k bounds, stepping to the first one blocking
      // each time takes k subproblems to get there; this takes one.
      for (Eigen::Index j = 0; j < n; ++j) {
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
      guess_working_set = false;
      continue;
    }
    guess_working_set = false;
    if (blocking >= 0) {
      if (*iterations >= max_iterations) {
        return StoppedWithoutMultipliers();  // not computed for this iterate
      }
      for (Eigen::Index j = 0; j < n; ++j) {
        if (state[j] == BoundState::kFree) u[j] = std::clamp(u[j] + step * (candidate_[j] - u[j]), lower[j], upper[j]);
      }
      released = -1;
      u[blocking] = blocking_at_upper ? upper[blocking] : lower[blocking];
      state[blocking] = blocking_at_upper ? BoundState::kAtUpper : BoundState::kAtLower;
      ++*iterations;
      continue;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (state[j] == BoundState::kFree) u[j] = std::clamp(candidate_[j], lower[j], upper[j]);
    }
    const Eigen::Index released_at_step = released;
    released = -1;
    if (equality) {
      // MIN-NORM from an infeasible start (stage 1 meets τ only to ~1e-10): while the free
      // columns cannot produce r, the iterate is the least-squares one and the bound to drop is
      // the one whose actuator, moved inward, reduces the miss e (the limit γ → ∞ of the WLS
      // multipliers, g_j ≈ −γ b_jᵀe): b⊥ᵀe > 0 at u̲, < 0 at ū, b⊥ the column outside the free
      // range. None: the caller sees the miss.
      const AxisVector& miss = column_qr_.inconsistency();
      const Scalar reach = TermsOfResidual(tau, u);
      if (miss.template lpNorm<Eigen::Infinity>() > options_.inconsistency_tolerance * reach) {
        const Scalar miss_norm = miss.norm();
        Eigen::Index release = -1;
        Scalar best = 0.0;
        for (Eigen::Index j = 0; j < n; ++j) {
          if (state[j] != BoundState::kAtLower && state[j] != BoundState::kAtUpper) continue;
          // b_j's part outside the free columns' range: b_jᵀe itself is swamped by the rounding
          // of e along that range when b_j nearly lies in it (cond(B) of 1e8).
          column_outside_ = B.col(j);
          column_qr_.RemoveRange(column_outside_);
          const Scalar outside = column_outside_.norm(), size = B.col(j).norm();
          if (!(outside > options_.inconsistency_cosine * size)) continue;  // adds no direction
          const Scalar push = column_outside_.dot(miss) / (outside * miss_norm);
          const Scalar inward = state[j] == BoundState::kAtLower ? push : -push;
          if (inward > options_.inconsistency_alignment && inward * outside / size > best) {
            best = inward * outside / size;
            release = j;
          }
        }
        if (release < 0) {
          gradient_.setZero();  // no KKT point of this problem: no multipliers to report
          return Status::kExact;
        }
        if (*iterations >= max_iterations) {
          return StoppedWithoutMultipliers();
        }
        released = release;
        released_from_upper = state[release] == BoundState::kAtUpper;
        state[release] = BoundState::kFree;
        ++*iterations;
        continue;
      }
    }
    // Bound multipliers g_j = D_j(u_j − u_p,j) − b_jᵀλ of the held actuators (eq. 48); drop the
    // most negative one beyond its rounding, if any (MostNegativeMultiplier).
    bool any_negative = false;
    HeldMultipliers(B, preferred, d, u, state, &any_negative);
    Eigen::Index release = any_negative ? MostNegativeMultiplier(B, tau, c, u, state, equality) : -1;
    // λ formed from u on the primal path carries Γ times the rounding of τ − Bu, which can hide
    // a true negative multiplier (0.14 against −0.09 at γ = 1e8,
    // data/regressions/wls_twin_multiplier_below_rounding_floor.json): before concluding that
    // none is negative, λ is solved from Sλ = r, far more accurate, and the multipliers retaken.
    if (release < 0 && any_negative && !equality && factor_primal_ &&
        SolveSchurMultiplier(B, tau, preferred, d, c, u, state)) {
      any_negative = false;
      HeldMultipliers(B, preferred, d, u, state, &any_negative);
      if (any_negative) release = MostNegativeMultiplier(B, tau, c, u, state, equality);
    }
    // A free actuator the zero-step rule clamped onto its bound (beyond it by more than
    // bound_tolerance) leaves the others at the minimiser for its unclamped value: with nothing
    // to release it is held and the subproblem solved again, unless a cycle was seen. The one
    // released last is held only beyond the zero-step slack (WLS; MIN-NORM keeps it free).
    // Kept case: data/regressions/wls_f32_zero_step_clamp_leaves_others_inconsistent.json.
    if (release < 0 && clamped && !cycling) {
      bool held = false;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
        // The one released last moves outward by rounding only; beyond the zero-step slack its
        // multiplier's sign was wrong: held again, and not released again in this Solve().
        const bool released_last = j == released_at_step;
        if (released_last && equality) continue;  // MIN-NORM's anti-cycling rule keeps it free
        const Scalar slack = (released_last ? options_.zero_step_tolerance : options_.bound_tolerance) *
                             (upper[j] - lower[j]);
        const bool beyond_upper = u[j] == upper[j] && candidate_[j] > upper[j] + slack;
        const bool beyond_lower = u[j] == lower[j] && candidate_[j] < lower[j] - slack;
        if (!beyond_upper && !beyond_lower) continue;
        state[j] = beyond_upper ? BoundState::kAtUpper : BoundState::kAtLower;
        held = true;
        if (released_last) barred_release_ = j;
      }
      if (held) {
        if (*iterations >= max_iterations) {
          return StoppedWithoutMultipliers();
        }
        ++*iterations;
        continue;
      }
    }
    if (release < 0) {
      if (equality) return Status::kExact;
      bool polished = false;
      if (options_.polish_effort && EffortUnresolved(B, tau, lower, upper, d, c, u, state)) {
        polished = true;
        polish_start_u_ = u;
        polish_start_state_ = state;
        KeepWlsFactor();
        int polish_changes = 0;
        if (PolishEffort(B, lower, upper, preferred, d, u, state, &polish_changes) == Status::kExact &&
            MovedBeyondResolution(u, polish_start_u_, lower, upper)) {
          polish_changes_ = polish_changes;  // reported apart from *iterations, the WLS method's
        } else {
          u = polish_start_u_;
          state = polish_start_state_;
        }
        RestoreWlsFactor();
      }
      // λ = Γ(τ − Bu) and the held multipliers from it are what HeldMultipliers just took, to
      // the bit, when λ was formed at this very u: formed from the subproblem's minimiser (the
      // primal path, the QR of S's square root), none of it clamped, no polish since.
      if (polished || clamped || !lambda_at_candidate_) RecoverMultipliers(B, tau, preferred, d, c, u, state);
      return Status::kExact;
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

template class BasicBoxActiveSet<double>;
template class BasicBoxActiveSet<float>;

}  // namespace ftalloc
