// BasicCompactWlsSolver: the primal active set and its subproblem (docs/compact-wls.md).
#include "compact_wls_solver.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>

#include "box_active_set_internal.h"
#include "cold.h"
#include "householder_kernels.h"
#include "small_kernels.h"  // AllFinite

namespace ftalloc {

using internal::BoundMultiplier;
using internal::Held;
using internal::Mobile;

template <typename Scalar>
FTALLOC_COLD void BasicCompactWlsSolver<Scalar>::SizeWorkspace(int axes, int actuators) {
  state_.resize(actuators);
  bounced_.resize(actuators);
  indices_.resize(2 * actuators);
  by_actuator_.resize(actuators, 2);
  gradient_.resize(actuators);
  // Ã (m×n), [R₁ᵀ; I] ((n+m)×m) and w (n+m), one after the other.
  work_.resize(axes * actuators + (actuators + axes) * (axes + 1));
  for (AxisVector* v :
       {&root_c_inverse_, &residual_, &rotated_, &column_, &lambda_, &scaled_h_, &stacked_h_, &row_size_}) {
    v->resize(axes);
  }
  rows_.resize(axes);
}

template <typename Scalar>
void BasicCompactWlsSolver<Scalar>::Start(const Problem& p, Vector& u) {
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    const Scalar lower = p.lower[j], upper = p.upper[j], preferred = p.preferred[j];
    u[j] = std::clamp(preferred, lower, upper);
    const bool mobile = lower < upper && Mobile(p.d[j]);
    root_d()[j] = mobile ? std::sqrt(p.d[j]) : Scalar(0);
    state_[j] = !mobile              ? BoundState::kPinned
                : preferred < lower ? BoundState::kAtLower
                : preferred > upper ? BoundState::kAtUpper
                                    : BoundState::kFree;
  }
  for (Eigen::Index i = 0; i < p.B.rows(); ++i) root_c_inverse_[i] = Scalar(1) / std::sqrt(p.c[i]);
  bounced_.setConstant(false);
  cycling_ = false;
  for (std::uint64_t& seen : seen_) seen = 0;
}

// rows_: the axes by decreasing largest |Ã_ij| over the free columns (Powell and Reid's row
// sorting). An axis no free column acts on then comes after every reflector's pivot row, so no
// reflector touches it: its r̃_i, however large, stays in r̂₂ exactly instead of leaking ε r̃_i
// into the reachable part.
template <typename Scalar>
void BasicCompactWlsSolver<Scalar>::OrderRows(const Problem& p, Eigen::Index f) {
  const Eigen::Index m = p.B.rows();
  for (Eigen::Index i = 0; i < m; ++i) {
    Scalar largest = 0;
    for (Eigen::Index k = 0; k < f; ++k) {
      const int j = free_list()[k];
      largest = std::max(largest, std::abs(p.B(i, j)) * root_d()[j]);
    }
    row_size_[i] = largest * root_c_inverse_[i];
    Eigen::Index at = i;  // insertion: stable, larger first
    for (; at > 0 && row_size_[rows_[at - 1]] < row_size_[i]; --at) rows_[at] = rows_[at - 1];
    rows_[at] = static_cast<int>(i);
  }
}

// The working set's minimiser. With z = D_F^-½(u_F − u_p,F), Ã = C^-½ B_F D_F^½ and
// r̃ = C^-½(τ − B_X u_X − B_F u_p,F), it is min ½‖z‖² + ½‖Ãz − r̃‖². The QR P Ã Π = QR (rows
// sorted, columns pivoted), its rows beyond the numerical rank k dropped, gives
// min ½‖z‖² + ½‖R₁z − r̂₁‖², r̂ = QᵀP r̃. Its z and residual y = r̂₁ − R₁z form the least-norm
// solution w = [z; y] of [R₁ I] w = r̂₁, taken from the QR of [R₁ᵀ; I]. Then
// λ = C^-½ Pᵀ Q [y; r̂₂]: the part of r̃ the free columns cannot reach, r̂₂, enters λ as it is and
// never z, so z stays free of the rounding of a demand far out of reach.
template <typename Scalar>
bool BasicCompactWlsSolver<Scalar>::SolveWorkingSet(const Problem& p, const Vector& u) {
  const Eigen::Index m = p.B.rows(), n = p.B.cols();
  lambda_ = p.tau;  // r in the axes' order, until λ is formed
  Eigen::Index f = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool free = state_[j] == BoundState::kFree;
    if (free) free_list()[f++] = static_cast<int>(j);
    const Scalar at = free ? p.preferred[j] : u[j];
    for (Eigen::Index i = 0; i < m; ++i) lambda_[i] -= p.B(i, j) * at;
  }
  OrderRows(p, f);
  for (Eigen::Index i = 0; i < m; ++i) {
    const int axis = rows_[i];
    residual_[i] = lambda_[axis] * root_c_inverse_[axis];
    for (Eigen::Index k = 0; k < f; ++k) {
      const int j = free_list()[k];
      work_[i + k * m] = p.B(axis, j) * root_d()[j] * root_c_inverse_[axis];  // Ã, rows sorted
    }
  }
  Eigen::Map<Matrix> scaled(work_.data(), m, f);
  Eigen::Map<AxisVector> scaled_h(scaled_h_.data(), std::min(m, f));
  internal::HouseholderQrInPlace(scaled, scaled_h, pivots());
  internal::ApplyQTranspose(scaled, scaled_h, residual_);
  // R_kk is rank beyond rounding when above rank_tolerance of the largest row still in play, row k:
  // the QR's rounding is row-wise, so a heavy axis does not hide the directions of the light ones.
  Eigen::Index rank = 0;
  while (rank < std::min(m, f) &&
         std::abs(scaled(rank, rank)) > options_.rank_tolerance * row_size_[rows_[rank]]) {
    ++rank;
  }

  Eigen::Map<Matrix> stacked(work_.data() + m * n, f + rank, rank);
  stacked.setZero();
  for (Eigen::Index a = 0; a < rank; ++a) {
    for (Eigen::Index b = a; b < f; ++b) stacked(b, a) = scaled(a, b);
    stacked(f + a, a) = Scalar(1);
  }
  Eigen::Map<AxisVector> stacked_h(stacked_h_.data(), rank);
  internal::HouseholderQrInPlace(stacked, stacked_h, nullptr);
  Eigen::Map<Vector> w(work_.data() + m * n + (n + m) * m, f + rank);
  w.setZero();
  for (Eigen::Index a = 0; a < rank; ++a) {  // w₁ = T⁻ᵀ r̂₁, T the triangle of [R₁ᵀ; I]
    Scalar sum = residual_[a];
    for (Eigen::Index b = 0; b < a; ++b) sum -= stacked(b, a) * w[b];
    w[a] = sum / stacked(a, a);
  }
  internal::ApplyQ(stacked, stacked_h, w);

  for (Eigen::Index k = 0; k < f; ++k) {
    const int j = free_list()[pivots()[k]];
    target()[j] = p.preferred[j] + root_d()[j] * w[k];
  }
  residual_.head(rank) = w.tail(rank);
  rotated_ = residual_;  // [y; r̂₂], for the multipliers (Pull)
  free_count_ = f;
  rank_ = rank;
  internal::ApplyQ(scaled, scaled_h, residual_);
  for (Eigen::Index i = 0; i < m; ++i) lambda_[rows_[i]] = residual_[i] * root_c_inverse_[rows_[i]];
  return internal::AllFinite(w) && internal::AllFinite(lambda_);
}

// The bound a free actuator's minimiser lies beyond by more than rounding (kAtLower, kAtUpper),
// or kFree: within bound_tolerance of the range it is clamped instead, and within
// zero_step_tolerance once a working set has come back (a cycle on a degenerate vertex).
template <typename Scalar>
BoundState BasicCompactWlsSolver<Scalar>::Beyond(const Problem& p, Eigen::Index j) {
  const Scalar tolerance = cycling_ ? options_.zero_step_tolerance : options_.bound_tolerance;
  const Scalar lower = p.lower[j], upper = p.upper[j], slack = tolerance * (upper - lower);
  const Scalar to = target()[j];
  return to < lower - slack ? BoundState::kAtLower : to > upper + slack ? BoundState::kAtUpper : BoundState::kFree;
}

// The ratio test towards the minimiser: the free actuator whose bound the step meets first, now
// held there, or −1 when the whole step stays within the box (u is then the minimiser).
// length: the fraction of the step taken (1 when none blocks).
template <typename Scalar>
int BasicCompactWlsSolver<Scalar>::Step(const Problem& p, Vector& u, Scalar& length) {
  int blocking = -1;
  BoundState side = BoundState::kFree;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    const BoundState beyond = state_[j] == BoundState::kFree ? Beyond(p, j) : BoundState::kFree;
    if (beyond == BoundState::kFree) continue;
    const Scalar bound = beyond == BoundState::kAtLower ? p.lower[j] : p.upper[j];
    const Scalar reach = (bound - u[j]) / (target()[j] - u[j]);  // in [0, 1): u is within the box
    if (reach < length) length = reach, blocking = static_cast<int>(j), side = beyond;
  }
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (state_[j] != BoundState::kFree) continue;
    u[j] = std::clamp(blocking < 0 ? target()[j] : u[j] + length * (target()[j] - u[j]), p.lower[j], p.upper[j]);
  }
  if (blocking >= 0) {
    u[blocking] = side == BoundState::kAtLower ? p.lower[blocking] : p.upper[blocking];
    state_[blocking] = side;
  }
  return blocking;
}

// The cold-start guess: every free actuator the first minimiser puts beyond a bound is held
// there at once, the others moved to it. Returns how many were held.
template <typename Scalar>
int BasicCompactWlsSolver<Scalar>::HoldViolators(const Problem& p, Vector& u) {
  int held = 0;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    if (state_[j] != BoundState::kFree) continue;
    u[j] = std::clamp(target()[j], p.lower[j], p.upper[j]);
    state_[j] = Beyond(p, j);
    held += state_[j] != BoundState::kFree;
  }
  return held;
}

// b_jᵀλ for a held actuator j, as (Qᵀã_j)ᵀ[y; r̂₂] / √d_j. A column within the free columns'
// span (its part beyond the rank within rank_tolerance of its size, a duplicate of a free one
// say) does not meet r̂₂: the demand out of the free set's reach, whose rounding would swamp its
// multiplier, is orthogonal to it.
template <typename Scalar>
Scalar BasicCompactWlsSolver<Scalar>::Pull(const Problem& p, Eigen::Index j) {
  const Eigen::Index m = p.B.rows();
  Scalar size = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    column_[i] = p.B(rows_[i], j) * root_d()[j] * root_c_inverse_[rows_[i]];
    size = std::max(size, std::abs(column_[i]));
  }
  const Eigen::Map<Matrix> scaled(work_.data(), m, free_count_);
  const Eigen::Map<AxisVector> scaled_h(scaled_h_.data(), std::min(m, free_count_));
  internal::ApplyQTranspose(scaled, scaled_h, column_);
  Scalar inside = 0, outside = 0, beyond = 0;
  for (Eigen::Index i = 0; i < m; ++i) {
    (i < rank_ ? inside : outside) += column_[i] * rotated_[i];
    if (i >= rank_) beyond = std::max(beyond, std::abs(column_[i]));
  }
  return (beyond > options_.rank_tolerance * size ? inside + outside : inside) / root_d()[j];
}

// g for every actuator (0 where free or pinned); the held actuator with the most negative
// bound multiplier beyond its rounding, in z's units (g_j √d_j), and not bounced, or −1.
template <typename Scalar>
int BasicCompactWlsSolver<Scalar>::Release(const Problem& p, const Vector& u) {
  int release = -1;
  Scalar most_negative = 0;
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    gradient_[j] = 0;
    if (!Held(state_[j])) continue;
    const Scalar pull = Pull(p, j);  // b_jᵀλ
    const Scalar effort = (u[j] - p.preferred[j]) / p.d[j];
    gradient_[j] = effort - pull;
    const Scalar multiplier = BoundMultiplier(state_[j], gradient_[j]);
    const Scalar rounding = options_.multiplier_tolerance * (std::abs(effort) + std::abs(pull));
    const Scalar scaled = multiplier * root_d()[j];
    if (!bounced_[j] && multiplier < -rounding && scaled < most_negative) {
      most_negative = scaled;
      release = static_cast<int>(j);
    }
  }
  return release;
}

// Whether the working set is one of the last few met after a release (by a 64-bit FNV-1a
// digest of the states); it is remembered either way.
template <typename Scalar>
bool BasicCompactWlsSolver<Scalar>::SeenBefore() {
  std::uint64_t digest = 14695981039346656037ull;
  for (Eigen::Index j = 0; j < state_.size(); ++j) {
    digest = (digest ^ static_cast<std::uint8_t>(state_[j])) * 1099511628211ull;
  }
  bool seen = false;
  for (const std::uint64_t earlier : seen_) seen = seen || earlier == digest;
  seen_[seen_count_++ % kRemembered] = digest;
  return seen;
}

template <typename Scalar>
Status BasicCompactWlsSolver<Scalar>::Solve(const Problem& p, Vector& u, int* iterations) {
  const int n = static_cast<int>(p.B.cols());
  const int cap = options_.max_iterations > 0 ? options_.max_iterations : 4 * n + 20;
  Start(p, u);
  int changes = 0, released = -1;
  for (bool first = true;; first = false) {
    if (!SolveWorkingSet(p, u)) {
      *iterations = changes;
      return Status::kNumericalFailure;
    }
    if (first) {  // the cold-start guess
      changes = HoldViolators(p, u);
      if (changes > 0) continue;
    }
    Scalar length = 1;
    const int blocking = Step(p, u, length);
    if (blocking < 0) {
      released = Release(p, u);
      if (released < 0) break;
      state_[released] = BoundState::kFree;
      cycling_ = cycling_ || SeenBefore();
    } else {
      // Back on the bound it was released from, at once: its multiplier's sign was rounding, and
      // releasing it again could cycle. It stays held for the rest of this solve.
      if (blocking == released && length == 0) bounced_[blocking] = true;
      released = -1;
    }
    if (++changes >= cap) {
      lambda_.setZero();
      gradient_.setZero();
      *iterations = changes;
      return Status::kMaxIterations;
    }
  }
  *iterations = changes;
  return Status::kExact;
}

template class BasicCompactWlsSolver<double>;
template class BasicCompactWlsSolver<float>;

}  // namespace ftalloc
