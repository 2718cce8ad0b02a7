// BasicBoxActiveSet: the subproblem of one working set — its factor (the primal H_FF, the Schur
// complement S, or a column QR), kept per free set, and its minimiser u_F and multiplier λ.
#include <algorithm>
#include <cmath>
#include <limits>

#include "box_active_set_internal.h"
#include "box_active_set.h"
#include "small_kernels.h"

namespace ftalloc {

using internal::Mobile;

// S depends only on B, d, c and the free set: refactored only when the free set changed
// (AdoptProblem() has compared B, d and c; a warm start on a fixed B re-solves with the factor
// it has). Fills candidate_ (u with the subproblem's minimiser on F) and lambda_.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveSubproblem(const Problem& p) {
  const FreeSet free = ScanFreeSet(p);
  // Few free actuators (|F| ≤ m): the primal system, smaller and free of u_p + D⁻¹Bᵀλ's
  // cancellation when λ is huge; otherwise the m×m S. F counts mobile actuators only: an immobile
  // one stays at u_p and would make S singular where Γ⁻¹ is tiny (float).
  bool primal = !p.equality && free.mobile <= p.B.rows();
  if (free.same_as_factor) primal = factor_.primal;  // the system the kept factor is of
  bool cacheable = false;
  if (!free.same_as_factor) {
    for (Eigen::Index j = 0; j < p.B.cols(); ++j) factor_.free[j] = p.state[j] == BoundState::kFree;
    factor_.valid = false;
    cacheable = !p.equality && factor_cache_.IsCacheable(p.B.cols());
    if (cacheable) FindKeptFactor(free.mask);
  }
  if (!factor_.valid) FactorSubproblem(p, free, primal, cacheable);
  candidate_ = p.u;
  lambda_at_candidate_ = false;
  if (factor_.primal) return SolvePrimal(p, free);
  // r = τ − B_X u_X − B_F u_p,F
  residual_ = p.tau;
  internal::SubtractProductOf(
      p.B, [&](Eigen::Index j) { return p.state[j] == BoundState::kFree ? p.preferred[j] : p.u[j]; },
      residual_.data());
  if (p.equality || factor_.by_qr) return SolveByColumnQr(p);
  return SolveSchur(p);
}

// One pass over the working set: whether the factor is of this free set, the free set as a mask
// and the mobile free actuators (in free_index_).
template <typename Scalar>
typename BasicBoxActiveSet<Scalar>::FreeSet BasicBoxActiveSet<Scalar>::ScanFreeSet(const Problem& p) {
  FreeSet free;
  free.same_as_factor = factor_.valid;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    const bool is_free = p.state[j] == BoundState::kFree;
    free.same_as_factor &= factor_.free[j] == is_free;
    if (j < 64) free.mask |= std::uint64_t{is_free} << j;
    const bool mobile = Mobile(p.d[j]);
    free.immobile_free |= is_free & !mobile;
    if (!is_free || !mobile) continue;
    if (free.mobile < kMaxAxes) free_index_[free.mobile] = static_cast<int>(j);
    ++free.mobile;
  }
  return free;
}

// WLS: this free set's factor kept from earlier (WlsFactorCache), used where it is kept.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::FindKeptFactor(std::uint64_t free_set) {
  const typename WlsFactorCache<Scalar>::Factor* kept = factor_cache_.Find(free_set);
  if (kept == nullptr) return false;
  SmallCholesky<AxisMatrix>& own = kept->primal ? cholesky_->primal_llt : cholesky_->llt;  // as a new factor would be
  kept->Restore(own);
  factor_.cholesky = &own;
  factor_.primal = kept->primal;
  factor_.by_qr = false;
  factor_.refine = kept->refine;
  factor_.rank = kept->rank;
  factor_.cancellation_gain = kept->cancellation_gain;
  factor_.schur_diagonal_max = kept->schur_diagonal_max;
  factor_.valid = true;
  return true;
}

// Factors the free set's system: the primal one if asked and well-conditioned, else S (WLS) or
// the QR of diag(√d_F)B_Fᵀ (MIN-NORM: S would square cond(B_F)). Kept for the next time this free
// set comes up (not the QR of S's square root: rare, and column_qr_ is shared with MIN-NORM).
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::FactorSubproblem(const Problem& p, const FreeSet& free, bool primal, bool cacheable) {
  ++factorizations_;
  if (primal) primal = FactorPrimal(p, free.mobile);
  factor_.primal = primal;
  factor_.by_qr = false;
  factor_.refine = false;
  if (p.equality) {
    factor_.rank = column_qr_.Factor(p.B, p.d, factor_.free, options_.equality_rank_tolerance);
  } else if (!primal) {
    FactorSchur(p);
  }
  if (cacheable && !factor_.by_qr) {
    typename WlsFactorCache<Scalar>::Factor& slot = factor_cache_.Add(free.mask);
    slot.primal = primal;
    slot.Keep(primal ? cholesky_->primal_llt : cholesky_->llt);  // a copy: the factor stays on the solver's own
    slot.refine = factor_.refine;
    slot.rank = static_cast<std::int8_t>(factor_.rank);
    slot.cancellation_gain = factor_.cancellation_gain;
    slot.schur_diagonal_max = factor_.schur_diagonal_max;
  }
  // MIN-NORM's factor is column_qr_ (and the polish's solver has no CholeskyStorage).
  factor_.cholesky = p.equality ? nullptr : primal ? &cholesky_->primal_llt : &cholesky_->llt;
  factor_.valid = true;
}

// H_FF = D_F + B_FᵀΓB_F. False where it is numerically indefinite (D_F ≪ B_FᵀΓB_F, B_F rank-
// deficient) or ill-conditioned ((max L_ii / min L_ii)² above refine_condition, which leaves twin
// fins split by ε·cond(H_FF)): the Schur form commands parallel columns of equal weight alike.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::FactorPrimal(const Problem& p, Eigen::Index free_count) {
  cholesky_->primal.resize(free_count, free_count);
  for (Eigen::Index a = 0; a < free_count; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      // b_aᵀΓb_b
      cholesky_->primal(a, b) = internal::WeightedColumnDot(p.B, free_index_[a], free_index_[b], p.c.data());
    }
    cholesky_->primal(a, a) += Effort(Scalar(1), p.d, free_index_[a]);  // D_a
  }
  cholesky_->primal_llt.compute(cholesky_->primal);
  const auto diagonal = cholesky_->primal_llt.matrixLLT().diagonal().cwiseAbs();
  const bool factored = cholesky_->primal_llt.info() == Eigen::Success;
  const bool ill_conditioned =
      factored && free_count > 0 && diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * diagonal.minCoeff();
  factor_.rank = static_cast<int>(free_count);
  return factored && !ill_conditioned;
}

// S = Γ⁻¹ + Σ_{j∈F} d_j b_j b_jᵀ (lower triangle), by Cholesky. Where ε·cond(S) > 1e-2 or Cholesky
// fails (Γ⁻¹ below the rounding of a rank-deficient B_F D_F B_Fᵀ), S's square root
// A = [diag(√d_F)B_Fᵀ; diag(√c)] by column-pivoted QR instead (cond(A) = √cond(S)).
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::FactorSchur(const Problem& p) {
  const Matrix& B = p.B;
  const Vector &d = p.d, &c = p.c;
  const Eigen::Index n = B.cols();
  cholesky_->schur.setZero();
  cholesky_->schur.diagonal() = c;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (factor_.free[j] && Mobile(d[j])) AddSymmetricRankOne(cholesky_->schur, B.data() + j * B.rows(), d[j]);
  }
  factor_.cancellation_gain = 0;
  for (Eigen::Index j = 0; j < n && options_.refine_free_commands; ++j) {
    if (!factor_.free[j] || !Mobile(d[j])) continue;
    const Scalar* column = B.data() + j * B.rows();
    Scalar size = 0;
    for (Eigen::Index i = 0; i < B.rows(); ++i) size += std::abs(column[i]);
    column_size_[j] = size;
    factor_.cancellation_gain = std::max(factor_.cancellation_gain, d[j] * size);
  }
  factor_.schur_diagonal_max = cholesky_->schur.diagonal().maxCoeff();
  cholesky_->llt.compute(cholesky_->schur);
  const bool schur_factored = cholesky_->llt.info() == Eigen::Success;
  // (max L_ii / min L_ii)² ≤ cond(S): a cheap lower estimate, within a small factor for m ≤ 6.
  const auto diagonal = cholesky_->llt.matrixLLT().diagonal().cwiseAbs();
  factor_.refine =
      schur_factored && diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * diagonal.minCoeff();
  factor_.rank = static_cast<int>(cholesky_->schur.rows());
  // Refinement contracts the error where ε·cond(S) ≤ 1e-2. (Dropping S's small eigenvalues
  // instead loses free-actuator directions in float; see docs/active-set-wls.md.)
  const Scalar schur_condition = Eigen::numext::abs2(diagonal.maxCoeff() / diagonal.minCoeff());
  factor_.by_qr = !schur_factored || !(schur_condition * std::numeric_limits<Scalar>::epsilon() <= Scalar(1e-2));
  if (factor_.by_qr) {
    factor_.refine = false;
    factor_.rank = column_qr_.Factor(B, d, factor_.free, options_.equality_rank_tolerance, &c);
  }
}

// The primal path: r_X = τ − B_X u_X (X: the held actuators and the immobile free ones, at u_p);
// u_F = H_FF⁻¹ (D_F u_p,F + B_FᵀΓ r_X); λ = Γ(τ − B u).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolvePrimal(const Problem& p, const FreeSet& free) {
  const Matrix& B = p.B;
  const Vector &d = p.d, &preferred = p.preferred;
  const States& state = p.state;
  for (Eigen::Index j = 0; j < B.cols() && free.immobile_free; ++j) {
    if (state[j] == BoundState::kFree && !Mobile(d[j])) candidate_[j] = preferred[j];
  }
  residual_ = p.tau;
  internal::SubtractProductOf(
      B, [&](Eigen::Index j) { return state[j] == BoundState::kFree && Mobile(d[j]) ? Scalar(0) : candidate_[j]; },
      residual_.data());
  ApplyDemandWeight(residual_, p.c, projected_);  // Γ r_X
  primal_rhs_.resize(free.mobile);
  for (Eigen::Index a = 0; a < free.mobile; ++a) {
    primal_rhs_[a] =
        Effort(preferred[free_index_[a]], d, free_index_[a]) + internal::ColumnDot(B, free_index_[a], projected_.data());
  }
  internal::CholeskySolveInPlace(*factor_.cholesky, primal_rhs_.data());
  for (Eigen::Index a = 0; a < free.mobile; ++a) candidate_[free_index_[a]] = primal_rhs_[a];
  residual_ = p.tau;
  internal::SubtractProduct(B, candidate_, residual_.data());
  ApplyDemandWeight(residual_, p.c, lambda_);
  lambda_source_ = LambdaSource::kFormedFromU;
  lambda_at_candidate_ = true;
  return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
}

// u_F = u_p,F + the column QR's minimum-norm step for r: MIN-NORM's (λ from the same factors);
// WLS's, D_F^-½ z_F from S's square root, after which λ = Γ(τ − Bu) is formed from that u (the
// QR's own λ is the minimum-norm one where the rank test cut a direction of Γ⁻¹ alone, which is
// where λ = Γe is largest).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveByColumnQr(const Problem& p) {
  const Eigen::Index n = p.B.cols();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (p.state[j] == BoundState::kFree) candidate_[j] = 0.0;
  }
  column_qr_.Solve(residual_, candidate_, lambda_);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (p.state[j] == BoundState::kFree) candidate_[j] += p.preferred[j];
  }
  if (p.equality) return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
  residual_ = p.tau;
  internal::SubtractProduct(p.B, candidate_, residual_.data());
  ApplyDemandWeight(residual_, p.c, lambda_);
  lambda_source_ = LambdaSource::kFormedFromU;
  lambda_at_candidate_ = true;
  return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
}

// The Schur path: λ = S⁻¹r (refined where S is ill-conditioned), u_F = u_p,F + D_F⁻¹B_Fᵀλ.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveSchur(const Problem& p) {
  lambda_source_ = LambdaSource::kSolved;
  lambda_ = residual_;
  lambda_factor_ = factor_.cholesky;
  lambda_schur_diagonal_max_ = factor_.schur_diagonal_max;
  internal::CholeskySolveInPlace(*factor_.cholesky, lambda_.data());
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (p.state[j] == BoundState::kFree) {
      candidate_[j] =
          p.preferred[j] + (Mobile(p.d[j]) ? p.d[j] * internal::ColumnDot(p.B, j, lambda_.data()) : Scalar(0));
    }
  }
  if (factor_.refine) RefineSchurMultiplier(p);
  if (options_.refine_free_commands) RefineFreeCommands(p);
  return internal::AllFinite(candidate_) && internal::AllFinite(lambda_);
}

// Iterative refinement of Sλ = r, residual through the primal: ρ = (τ − Bu) − Γ⁻¹λ, what leaves
// g_F = B_Fᵀ(λ − Γ(τ − Bu)) non-zero (cond(S) 1e12 leaves it at 1e-5 of H_FF·range). Each step
// contracts the error by ~ε_mach·cond(S): up to kRefinementSteps, until rounding.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RefineSchurMultiplier(const Problem& p) {
  lambda_source_ = LambdaSource::kFormedFromU;  // until it converges
  for (int step = 0; step < kRefinementSteps; ++step) {
    projected_ = p.tau;
    internal::SubtractProduct(p.B, candidate_, projected_.data());
    projected_ -= p.c.cwiseProduct(lambda_);
    internal::CholeskySolveInPlace(*factor_.cholesky, projected_.data());
    lambda_ += projected_;
    for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
      if (p.state[j] == BoundState::kFree && Mobile(p.d[j])) {
        candidate_[j] += p.d[j] * internal::ColumnDot(p.B, j, projected_.data());
      }
    }
    if (projected_.template lpNorm<Eigen::Infinity>() <=
        4.0 * std::numeric_limits<Scalar>::epsilon() * lambda_.template lpNorm<Eigen::Infinity>()) {
      lambda_source_ = LambdaSource::kRefined;
      return;  // converged to rounding
    }
  }
}

// u_F = u_p,F + D_F⁻¹B_Fᵀλ sums terms of size d_j|b_j|ᵀ|λ|; for a huge λ (τ far out of reach) they
// cancel to a small u_j that keeps their rounding, which the gradient multiplies by γ|b|². One
// Newton step removes it: g_F formed from u, δu_F = −H_FF⁻¹g_F, H_FF⁻¹ = D_F⁻¹ − D_F⁻¹B_FᵀS⁻¹B_F D_F⁻¹
// (Woodbury, S's factor). Run only past kCancellationBits = 16 bits of u_j's range.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RefineFreeCommands(const Problem& p) {
  const Matrix& B = p.B;
  const Vector &d = p.d, &preferred = p.preferred;
  const States& state = p.state;
  const Eigen::Index m = B.rows();
  Scalar lambda_size = 0;
  for (Eigen::Index i = 0; i < m; ++i) lambda_size = std::max(lambda_size, std::abs(lambda_[i]));
  constexpr Scalar kCancellation = Scalar(1ull << kCancellationBits);
  // A screen over the whole free set first (d_j|b_j|ᵀ|λ| ≤ cancellation_gain·‖λ‖∞, ranges ≥
  // smallest_range_), then actuator by actuator.
  if (!(factor_.cancellation_gain * lambda_size > kCancellation * smallest_range_)) return;
  bool cancels = false;
  for (Eigen::Index j = 0; j < B.cols() && !cancels; ++j) {
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    cancels = d[j] * column_size_[j] * lambda_size > kCancellation * (p.upper[j] - p.lower[j]);
  }
  if (!cancels) return;
  // Γ(τ − Bu) at the current u, then D_F⁻¹g_F = (u_F − u_p,F) − D_F⁻¹B_FᵀΓ(τ − Bu).
  projected_ = p.tau;
  internal::SubtractProduct(B, candidate_, projected_.data());
  ApplyDemandWeight(projected_, p.c, projected_);
  residual_.setZero();  // B_F D_F⁻¹ g_F
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    newton_[j] = 0.0;
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    newton_[j] = (candidate_[j] - preferred[j]) - d[j] * internal::ColumnDot(B, j, projected_.data());
    const Scalar* column = B.data() + j * m;
    for (Eigen::Index i = 0; i < m; ++i) residual_[i] += newton_[j] * column[i];
  }
  internal::CholeskySolveInPlace(*factor_.cholesky, residual_.data());  // S⁻¹B_F D_F⁻¹ g_F
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] != BoundState::kFree || !Mobile(d[j])) continue;
    candidate_[j] -= newton_[j] - d[j] * internal::ColumnDot(B, j, residual_.data());
  }
}

// WLS on the primal path: λ = S⁻¹r with S = Γ⁻¹ + B_F D_F B_Fᵀ and r = τ − B_X u_X − B_F u_p,F, by
// Woodbury the same λ as Γ(τ − Bu) at the subproblem's minimiser, without the cancellation in
// τ − Bu. Leaves S's factor in cholesky_->llt (free on the primal path). False when Cholesky fails or one
// solve is not accurate (the Schur path's refinement criterion).
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::SolveSchurMultiplier(const Problem& p) {
  const Matrix& B = p.B;
  const States& state = p.state;
  cholesky_->schur.setZero();
  cholesky_->schur.diagonal() = p.c;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kFree) AddSymmetricRankOne(cholesky_->schur, B.data() + j * B.rows(), p.d[j]);
  }
  projected_ = p.tau;  // r (residual_ keeps τ − Bu, the demand miss, should this fail)
  internal::SubtractProductOf(
      B, [&](Eigen::Index j) { return state[j] == BoundState::kFree ? p.preferred[j] : p.u[j]; }, projected_.data());
  cholesky_->llt.compute(cholesky_->schur);
  if (cholesky_->llt.info() != Eigen::Success) return false;
  const auto diagonal = cholesky_->llt.matrixLLT().diagonal().cwiseAbs();
  if (diagonal.maxCoeff() > std::sqrt(options_.refine_condition) * diagonal.minCoeff()) return false;
  lambda_ = projected_;
  lambda_factor_ = &cholesky_->llt;
  lambda_schur_diagonal_max_ = cholesky_->schur.diagonal().maxCoeff();
  internal::CholeskySolveInPlace(cholesky_->llt, lambda_.data());
  lambda_source_ = LambdaSource::kSolved;
  lambda_at_candidate_ = false;
  return internal::AllFinite(lambda_);
}

#define FTALLOC_BOX_SUBPROBLEM(Scalar)                                                                         \
  template bool BasicBoxActiveSet<Scalar>::SolveSubproblem(const Problem&);                                    \
  template BasicBoxActiveSet<Scalar>::FreeSet BasicBoxActiveSet<Scalar>::ScanFreeSet(const Problem&);          \
  template bool BasicBoxActiveSet<Scalar>::SolvePrimal(const Problem&, const FreeSet&);                        \
  template bool BasicBoxActiveSet<Scalar>::SolveByColumnQr(const Problem&);                                    \
  template bool BasicBoxActiveSet<Scalar>::SolveSchur(const Problem&);                                         \
  template bool BasicBoxActiveSet<Scalar>::FindKeptFactor(std::uint64_t);                                      \
  template void BasicBoxActiveSet<Scalar>::FactorSubproblem(const Problem&, const FreeSet&, bool, bool);       \
  template bool BasicBoxActiveSet<Scalar>::FactorPrimal(const Problem&, Eigen::Index);                         \
  template void BasicBoxActiveSet<Scalar>::FactorSchur(const Problem&);                                        \
  template void BasicBoxActiveSet<Scalar>::RefineSchurMultiplier(const Problem&);                              \
  template void BasicBoxActiveSet<Scalar>::RefineFreeCommands(const Problem&);                                 \
  template bool BasicBoxActiveSet<Scalar>::SolveSchurMultiplier(const Problem&);
FTALLOC_BOX_SUBPROBLEM(double)
FTALLOC_BOX_SUBPROBLEM(float)
#undef FTALLOC_BOX_SUBPROBLEM

}  // namespace ftalloc
