#include "closest_attainable_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>


namespace ftalloc {
namespace {

// out = W(τ − Bu) accumulated in a wider type (long double for double, double for float) and
// rounded once: τ − Bu is a small difference of terms of size ‖τ‖ + Σ|b_j||u_j|, and the signs
// of b_jᵀν that decide stage 1's working set on a nearly rank-deficient B (cosines ~1e-7 of
// ‖b_j‖‖ν‖ with ‖ν‖ ~ 1e-9) are below double's rounding of those terms; the wider
// accumulation puts that rounding ~2000× lower (64-bit mantissa), beside the rounding of ν
// itself (ε of ‖ν‖).
template <typename Scalar, typename Matrix, typename Vector, typename AxisVector>
void WideResidual(const Matrix& B, const Vector& tau, const Vector& u, const Vector& weight, AxisVector& out) {
  using Wide = std::conditional_t<std::is_same_v<Scalar, float>, double, long double>;
  for (Eigen::Index i = 0; i < B.rows(); ++i) {
    Wide sum = static_cast<Wide>(tau[i]);
    for (Eigen::Index j = 0; j < B.cols(); ++j) sum -= static_cast<Wide>(B(i, j)) * static_cast<Wide>(u[j]);
    out[i] = static_cast<Scalar>(sum * static_cast<Wide>(weight[i]));
  }
}

template <typename Scalar>
constexpr Scalar WideEpsilon() {
  using Wide = std::conditional_t<std::is_same_v<Scalar, float>, double, long double>;
  return static_cast<Scalar>(std::numeric_limits<Wide>::epsilon());
}

}  // namespace

template <typename Scalar>
void BasicClosestAttainablePolish<Scalar>::Resize(int axes, int actuators) {
  qr_.Resize(axes, actuators);
  weighted_B_.resize(axes, actuators);
  free_.resize(actuators);
  step_.resize(actuators);
  current_.resize(actuators);
  working_.resize(actuators);
  residual_.resize(axes);
  lambda_.resize(axes);
  normal_.resize(axes);
}

template <typename Scalar>
bool BasicClosestAttainablePolish<Scalar>::Polish(const Matrix& B, const Vector& tau, const Vector& lower,
                                                  const Vector& upper, const Vector& d, const Vector& demand_weight,
                                                  State& state, double rank_tolerance, double cosine,
                                                  double bound_tolerance, Vector& u) {
  const Eigen::Index m = B.rows(), n = B.cols();
  auto mobile = [&](Eigen::Index j) { return d[j] >= std::numeric_limits<Scalar>::min(); };
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) weighted_B_(i, j) = demand_weight[i] * B(i, j);
  }
  working_ = state;
  current_ = u;
  const Scalar largest_weight2 = demand_weight.cwiseAbs2().maxCoeff();
  const int max_changes = static_cast<int>(n) + 4;
  Eigen::Index released = -1;
  bool released_from_upper = false;
  for (int changes = 0;; ++changes) {
    for (Eigen::Index j = 0; j < n; ++j) free_[j] = working_[j] == BoundState::kFree && mobile(j);
    qr_.Factor(weighted_B_, d, free_, rank_tolerance);
    // r = W_v(τ − Bu); δ_F the least-squares (least D₁-norm) solution of W_v B_F δ_F = r.
    WideResidual<Scalar>(B, tau, current_, demand_weight, residual_);
    step_.setZero();
    qr_.Solve(residual_, step_, lambda_);
    if (!step_.allFinite()) return false;
    // (1) The largest step along δ that stays in the box; an overshoot by rounding
    // (bound_tolerance of the range) is clamped, and the actuator released last is not blocked
    // at the bound it left (its multiplier said inward; outward is rounding) — but it is at the
    // other one: a step across its whole range was clamped there unblocked, the other free
    // actuators moved the full step with it, and the polish failed on the ν that left
    // (data/regressions/sls_polish_released_actuator_crosses_its_range.json).
    Scalar alpha = 1;
    Eigen::Index blocking = -1;
    bool blocking_at_upper = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!free_[j] || step_[j] == 0.0) continue;
      const Scalar slack = static_cast<Scalar>(bound_tolerance) * (upper[j] - lower[j]);
      const Scalar target = current_[j] + step_[j];
      const bool left_upper = j == released && released_from_upper;
      const bool left_lower = j == released && !released_from_upper;
      if (!left_upper && target > upper[j] + slack && (upper[j] - current_[j]) < alpha * step_[j]) {
        alpha = (upper[j] - current_[j]) / step_[j];
        blocking = j;
        blocking_at_upper = true;
      } else if (!left_lower && target < lower[j] - slack && (lower[j] - current_[j]) > alpha * step_[j]) {
        alpha = (lower[j] - current_[j]) / step_[j];
        blocking = j;
        blocking_at_upper = false;
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (free_[j]) current_[j] = std::clamp(current_[j] + alpha * step_[j], lower[j], upper[j]);
    }
    released = -1;
    if (blocking >= 0) {
      if (changes >= max_changes) return false;
      current_[blocking] = blocking_at_upper ? upper[blocking] : lower[blocking];
      working_[blocking] = blocking_at_upper ? BoundState::kAtUpper : BoundState::kAtLower;
      continue;
    }
    // ν = W_v²(τ − Bu) at the corrected command, accumulated wide: its rounding is the wide
    // type's ε of the terms of τ − Bu, plus ε_mach of ν itself (in `cosine`'s share).
    WideResidual<Scalar>(B, tau, current_, demand_weight, normal_);
    normal_.array() *= demand_weight.array();
    Scalar terms = tau.template lpNorm<Eigen::Infinity>();
    for (Eigen::Index j = 0; j < n; ++j) terms += B.col(j).template lpNorm<Eigen::Infinity>() * std::abs(current_[j]);
    const Scalar noise = 16 * WideEpsilon<Scalar>() * terms * largest_weight2;
    const Scalar normal_size = normal_.norm();
    // Free columns spanning every axis and u meeting τ to the rounding of the solve (ε_mach of
    // the terms, not the wide ε below): the least-squares value 0, so τ* = τ whatever ν's
    // direction — ν is then the solve's rounding in no particular direction, and (2) would fail
    // on it in float: an attainable demand declared unattainable
    // (data/regressions/sls_f32_attained_closest_point_rejected_on_rounding.json). A step
    // clamped at a bound (the actuator released last) leaves a real miss: checked as before.
    if (qr_.rank() == m &&
        normal_.template lpNorm<Eigen::Infinity>() <=
            16 * static_cast<Scalar>(n) * std::numeric_limits<Scalar>::epsilon() * terms * largest_weight2) {
      break;
    }
    // (2) free: b_jᵀν = 0 (the projection, to B_F's conditioning); (3) held: b_jᵀν ≥ 0 at ū,
    // ≤ 0 at u̲ (nothing gained inward). The worst held one beyond rounding is released.
    Eigen::Index release = -1;
    Scalar worst = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!mobile(j) || working_[j] == BoundState::kPinned || lower[j] == upper[j]) continue;
      const Scalar size = B.col(j).norm();
      const Scalar along = B.col(j).dot(normal_);
      const Scalar tolerance = size * (static_cast<Scalar>(cosine) * normal_size + noise);
      if (working_[j] == BoundState::kFree) {
        if (!(std::abs(along) <= tolerance)) return false;  // B_F beyond what the QR resolves
        continue;
      }
      const Scalar inward = working_[j] == BoundState::kAtUpper ? -along : along;
      if (inward > tolerance && inward / size > worst) {
        worst = inward / size;
        release = j;
      }
    }
    if (release < 0) break;  // stage 1's KKT point
    if (changes >= max_changes) return false;
    released_from_upper = working_[release] == BoundState::kAtUpper;
    working_[release] = BoundState::kFree;
    released = release;
  }
  u = current_;
  state = working_;
  return true;
}

template class BasicClosestAttainablePolish<double>;
template class BasicClosestAttainablePolish<float>;

}  // namespace ftalloc
