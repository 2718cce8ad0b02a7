// BasicBoxActiveSet: the bound multipliers g_j = D_j(u_j − u_p,j) − b_jᵀλ (eq. 48), the rounding
// they carry (multiplier_tolerance of their own terms and, WLS, λ's), the bound to release, and
// whether λ's rounding leaves the effort along B's null space unresolved (the polish's trigger).
#include <algorithm>
#include <cmath>
#include <limits>

#include "box_active_set_internal.h"
#include "box_active_set.h"
#include "small_kernels.h"

namespace ftalloc {

using internal::BoundMultiplier;
using internal::Mobile;

// The held actuator to release, or −1. λ formed from u on the primal path carries Γ times the
// rounding of τ − Bu, which can hide a true negative multiplier: before concluding that none is
// negative, λ is solved from Sλ = r, far more accurate, and the multipliers retaken.
template <typename Scalar>
Eigen::Index BasicBoxActiveSet<Scalar>::ReleaseByMultiplier(const Problem& p) {
  bool any_negative = HeldMultipliers(p);
  Eigen::Index release = any_negative ? MostNegativeMultiplier(p) : -1;
  if (release < 0 && any_negative && !p.equality && factor_.primal && SolveSchurMultiplier(p)) {
    any_negative = HeldMultipliers(p);
    if (any_negative) release = MostNegativeMultiplier(p);
  }
  return release;
}

// g_j for the held actuators from lambda_ (0 where free), each one's scale |D_j(u_j − u_p,j)| +
// |b_jᵀλ| in multiplier_scale_. True when some held multiplier is negative.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::HeldMultipliers(const Problem& p) {
  const Vector &d = p.d, &u = p.u, &preferred = p.preferred;
  const States& state = p.state;
  bool negative = false;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    multiplier_scale_[j] = 0.0;
    if (state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = internal::ColumnDot(p.B, j, lambda_.data());  // b_jᵀλ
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
    negative |= BoundMultiplier(state[j], g) < 0.0;
  }
  return negative;
}

// The held actuator whose multiplier is the most negative beyond its rounding, or −1 (releasing
// on rounding moves u_j outward, blocks at once and cycles). Rounding: multiplier_tolerance of
// its own two terms (not of the largest over all actuators, which hides light actuators when
// weights spread over 1e4) and, WLS, λ's (MultiplierNoise).
template <typename Scalar>
Eigen::Index BasicBoxActiveSet<Scalar>::MostNegativeMultiplier(const Problem& p) {
  const States& state = p.state;
  const Scalar rounding = p.equality ? Scalar(0) : DemandRounding(p.tau, p.u);
  Scalar most_negative = 0.0;
  Eigen::Index release = -1;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (!internal::Held(state[j]) || j == barred_release_) continue;
    Scalar multiplier = BoundMultiplier(state[j], gradient_[j]) + options_.multiplier_tolerance * multiplier_scale_[j];
    if (!p.equality && multiplier < most_negative) {
      multiplier += MultiplierNoise(p.B, p.c, j, rounding);  // beyond the noise only
    }
    if (multiplier < most_negative) {
      most_negative = multiplier;
      release = j;
    }
  }
  return release;
}

// WLS: λ = Γ(τ − Bu) from the final u (exact for that u, whereas S⁻¹r carries S's conditioning,
// up to γ|B|², into λ), then g = D(u − u_p) − Bᵀλ.
template <typename Scalar>
void BasicBoxActiveSet<Scalar>::RecoverMultipliers(const Problem& p) {
  const Vector &d = p.d, &u = p.u, &preferred = p.preferred;
  residual_ = p.tau;
  internal::SubtractProduct(p.B, u, residual_.data());
  ApplyDemandWeight(residual_, p.c, lambda_);
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (p.state[j] == BoundState::kFree) {
      gradient_[j] = 0.0;
      continue;
    }
    const Scalar pull = internal::ColumnDot(p.B, j, lambda_.data());
    const Scalar offset = u[j] - preferred[j];
    if (Mobile(d[j])) {
      gradient_[j] = Effort(offset, d, j) - pull;
    } else {
      gradient_[j] = offset == 0.0 ? -pull : std::copysign(std::numeric_limits<Scalar>::infinity(), offset);
    }
  }
}

// ‖τ‖∞ + Σ_j ‖b_j‖∞ |u_j|: the size of the terms of τ − Bu, which its rounding is a multiple of.
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::TermsOfResidual(const Vector& tau, const Vector& u) const {
  Scalar terms = tau.template lpNorm<Eigen::Infinity>();
  for (Eigen::Index j = 0; j < u.size(); ++j) terms += problem_.column_size_max[j] * std::abs(u[j]);
  return terms;
}

// 4ε(‖τ‖∞ + Σ‖b_j‖∞|u_j|), the rounding of τ − Bu per axis; sets lambda_noise_ = Γ × it.
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::DemandRounding(const Vector& tau, const Vector& u) {
  const Scalar rounding = 4 * std::numeric_limits<Scalar>::epsilon() * TermsOfResidual(tau, u);
  lambda_noise_ = problem_.demand_weight * rounding;
  return rounding;
}

// WLS: the rounding in b_jᵀλ for held actuator j, whichever way λ was obtained: |b_j|ᵀ|Γ|·ρ when
// formed from u (large at Γ ~ 1e12), far less when solved from Sλ = r. `rounding` from
// DemandRounding().
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::MultiplierNoise(const Matrix& B, const Vector& c, Eigen::Index j, Scalar rounding) {
  return lambda_source_ == LambdaSource::kFormedFromU ? B.col(j).cwiseAbs().dot(lambda_noise_)
                                                      : SolvedMultiplierNoise(B, c, j, rounding);
}

// The rounding in b_jᵀλ when λ was solved from Sλ = r, through S⁻¹ from r's rounding
// ‖δr‖₂ ≤ √m·ρ and the solve's (docs/active-set-wls.md, 'Multipliers from Sλ = r'):
//  - one Cholesky solve: |b_jᵀδλ| ≤ ‖S⁻¹b_j‖₂(√m ρ + 4mε‖S‖‖λ‖), ‖S‖ ≤ m·max S_ii;
//  - refined: |b_jᵀδλ| ≤ ‖S⁻¹b_j‖₂(√m ρ + 4ε‖Γ⁻¹λ‖) + 4ε‖λ‖‖b_j‖.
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

// The same from the norms (or bounds on them): ‖b_j‖₂, ‖λ‖₂ and ‖Γ⁻¹λ‖₂ (the last two read only
// as λ's source needs them). ‖S‖ ≤ m·max S_ii of the S λ was solved with (cholesky_->schur may hold
// another: a kept factor is used without assembling S).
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
  const Scalar schur_norm = m * lambda_schur_diagonal_max_;
  return inverse_column_norm * (root_axes_ * residual_rounding + 4 * m * epsilon * schur_norm * lambda_norm);
}

// A bound on every actuator's multiplier noise that needs no per-column work: |B_ij| ≤ β, so the
// rounding of τ − Bu is ≤ 4ε(‖τ‖∞ + β‖u‖₁), ‖b_j‖ ≤ √m β, |b_j|ᵀ|Γ| ≤ β Σ 1/c, ‖u‖₁ ≤ box_size_,
// ‖λ‖₂ ≤ ‖λ‖₁ and ‖Γ⁻¹λ‖₂ ≤ ‖Γ⁻¹λ‖₁. Looser only sends more solves to EffortUnresolved()'s exact test.
template <typename Scalar>
Scalar BasicBoxActiveSet<Scalar>::EffortNoiseBound(const Problem& p) const {
  Scalar tau_size = 0;  // ‖τ‖∞
  for (Eigen::Index i = 0; i < p.tau.size(); ++i) tau_size = std::max(tau_size, std::abs(p.tau[i]));
  const Scalar epsilon = std::numeric_limits<Scalar>::epsilon();
  const Scalar rounding_bound = 4 * epsilon * (tau_size + problem_.largest_entry * box_size_);
  if (lambda_source_ == LambdaSource::kFormedFromU) {
    return problem_.largest_entry * rounding_bound * problem_.demand_weight_sum;
  }
  Scalar lambda_sum = 0, penalty_sum = 0;
  for (Eigen::Index i = 0; i < p.B.rows(); ++i) {
    lambda_sum += std::abs(lambda_[i]);
    penalty_sum += std::abs(p.c[i] * lambda_[i]);
  }
  return SolvedMultiplierNoiseFrom(problem_.largest_demand_weight, Scalar(1), lambda_sum, penalty_sum,
                                   rounding_bound) *
         root_axes_ * problem_.largest_entry;
}

// Whether λ's rounding can move an actuator along B's null space by more than effort_resolution
// of its range: a free actuator j is stationary only to d_j × the rounding of b_jᵀλ, and a held
// one whose multiplier is within that rounding may belong free. Screened first (EffortNoiseBound,
// at most the largest d_j over the smallest range), so that mostly no actuator is looked at.
template <typename Scalar>
bool BasicBoxActiveSet<Scalar>::EffortUnresolved(const Problem& p) {
  const Matrix& B = p.B;
  const Vector &d = p.d, &lower = p.lower, &upper = p.upper;
  const States& state = p.state;
  const Scalar noise_bound = EffortNoiseBound(p);
  if (!(noise_bound * problem_.largest_inverse_weight > options_.effort_resolution * smallest_range_)) return false;
  bool any_mobile = false;
  for (Eigen::Index j = 0; j < B.cols() && !any_mobile; ++j) {
    any_mobile = state[j] != BoundState::kPinned && Mobile(d[j]) &&
                 noise_bound * d[j] > options_.effort_resolution * (upper[j] - lower[j]);
  }
  if (!any_mobile) return false;
  const Scalar rounding = DemandRounding(p.tau, p.u);
  // S ⪰ Γ⁻¹ = diag(c), so ‖S⁻¹b_j‖ ≤ ‖b_j‖ / min c: a bound that spares most actuators the solve
  // (the noise is linear in ‖S⁻¹b_j‖ and ‖b_j‖: its value at ‖b_j‖ = 1 scales).
  const bool solved = lambda_source_ != LambdaSource::kFormedFromU;
  const Scalar unit_bound =
      solved ? SolvedMultiplierNoiseThrough(problem_.largest_demand_weight, B, p.c, -1, rounding) : Scalar(0);
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (state[j] == BoundState::kPinned || !Mobile(d[j])) continue;
    // A free command is as accurate as the subproblem's solve: λ's rounding reaches it only through
    // the QR of S's square root (u_F = u_p + D_F^-½ z_F cancels λ's scale); Cholesky of S
    // (refined) or of a well-conditioned primal system is accurate whatever λ's rounding.
    if (state[j] == BoundState::kFree && !factor_.by_qr) continue;
    const Scalar allowed = options_.effort_resolution * (upper[j] - lower[j]);
    if (solved && !(unit_bound * B.col(j).norm() * d[j] > allowed)) continue;
    const Scalar noise = MultiplierNoise(B, p.c, j, rounding);
    if (!(noise * d[j] > allowed)) continue;
    if (state[j] == BoundState::kFree ||
        BoundMultiplier(state[j], gradient_[j]) <= options_.multiplier_tolerance * multiplier_scale_[j] + noise) {
      return true;
    }
  }
  return false;
}

#define FTALLOC_BOX_MULTIPLIERS(Scalar)                                                                            \
  template Eigen::Index BasicBoxActiveSet<Scalar>::ReleaseByMultiplier(const Problem&);                            \
  template bool BasicBoxActiveSet<Scalar>::HeldMultipliers(const Problem&);                                        \
  template Eigen::Index BasicBoxActiveSet<Scalar>::MostNegativeMultiplier(const Problem&);                         \
  template void BasicBoxActiveSet<Scalar>::RecoverMultipliers(const Problem&);                                     \
  template Scalar BasicBoxActiveSet<Scalar>::TermsOfResidual(const Vector&, const Vector&) const;                  \
  template Scalar BasicBoxActiveSet<Scalar>::DemandRounding(const Vector&, const Vector&);                         \
  template Scalar BasicBoxActiveSet<Scalar>::MultiplierNoise(const Matrix&, const Vector&, Eigen::Index, Scalar);  \
  template Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoise(const Matrix&, const Vector&, Eigen::Index,     \
                                                                   Scalar);                                        \
  template Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoiseThrough(Scalar, const Matrix&, const Vector&,    \
                                                                          Eigen::Index, Scalar) const;             \
  template Scalar BasicBoxActiveSet<Scalar>::SolvedMultiplierNoiseFrom(Scalar, Scalar, Scalar, Scalar, Scalar)     \
      const;                                                                                                       \
  template Scalar BasicBoxActiveSet<Scalar>::EffortNoiseBound(const Problem&) const;                               \
  template bool BasicBoxActiveSet<Scalar>::EffortUnresolved(const Problem&);
FTALLOC_BOX_MULTIPLIERS(double)
FTALLOC_BOX_MULTIPLIERS(float)
#undef FTALLOC_BOX_MULTIPLIERS

}  // namespace ftalloc
