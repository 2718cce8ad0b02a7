#include "peer_wls.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "demand_met.h"
#include "small_kernels.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc::peers {
namespace {
constexpr double kLargestWeight = std::numeric_limits<double>::max() * 0x1p-8;

// γ(w_v,i τ_i)² at most DBL_MAX·2⁻⁵², as active-set-wls clamps it: beyond, τ_i is clamped there
// (still ~1e140 past any reach). Returns the first clamped axis, −1 if none.
int ClampUnrepresentableDemand(const EffectiveProblem& problem, Eigen::VectorXd& tau) {
  constexpr double kLargestTerm = std::numeric_limits<double>::max() * 0x1p-52;
  int first = -1;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double weighted = problem.demand_weight[i] * tau[i];
    if (!(problem.gamma * weighted * weighted > kLargestTerm)) continue;
    first = first < 0 ? static_cast<int>(i) : first;
    tau[i] = std::copysign(std::sqrt(kLargestTerm / problem.gamma) / problem.demand_weight[i], tau[i]);
  }
  return first;
}
}  // namespace

// Per actuator j: Σ_i |b_ij|·axis_force_scale_i / c_i, a bound on |B_jᵀλ| for any λ the demand
// can produce (column-major raw loops: m ≤ 6).
void PeerWlsAllocator::BoundColumnForces(const EffectiveProblem& problem) {
  const Eigen::Index m = problem.B.rows(), n = problem.B.cols();
  const double* c = weights_.c().data();
  const double* scale = problem.axis_force_scale.data();
  double weighted_scale[kMaxAxes];
  for (Eigen::Index i = 0; i < m; ++i) weighted_scale[i] = scale[i] / c[i];
  column_force_bound_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* b = problem.B.col(j).data();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) sum += std::abs(b[i]) * weighted_scale[i];
    column_force_bound_[j] = sum;
  }
}

// H, and the map f = −(q + P r) from the demand's residual r = τ − B_R u_R: P = S⁻¹B_Fᵀγ W_v²,
// q = S⁻¹W_F u_p,F. All depend on the actuators' side only (actuators_id) and F.
void PeerWlsAllocator::FormHessian(const EffectiveProblem& problem) {
  const int k = static_cast<int>(movable_.size());
  const int m = problem.axes();
  const Eigen::VectorXd& d = weights_.d();
  const Eigen::VectorXd& c = weights_.c();  // 1/(γW_v²)
  qp_.H.resize(k, k);  // K first, then scaled
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b <= a; ++b) {
      const int i = movable_[a], j = movable_[b];
      double entry = internal::WeightedColumnDot(problem.B, i, j, c.data());  // b_iᵀΓb_j
      if (a == b) entry += 1.0 / d[i];
      qp_.H(a, b) = entry;
    }
  }
  qp_.scale = qp_.H.diagonal().cwiseSqrt();
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b <= a; ++b) {
      qp_.H(a, b) = a == b ? 1.0 : qp_.H(a, b) / qp_.scale[a] / qp_.scale[b];
      qp_.H(b, a) = qp_.H(a, b);
    }
  }
  gradient_map_.resize(m, k);
  gradient_offset_.resize(k);
  for (int a = 0; a < k; ++a) {
    const int j = movable_[a];
    const double scale = qp_.scale[a];
    for (int i = 0; i < m; ++i) gradient_map_(i, a) = problem.B(i, j) / c[i] / scale;
    // (W_j/S_j) u_p,j with W_j/S_j ≤ √W_j: no overflow where W_j is large.
    gradient_offset_[a] = problem.preferred[j] * (1.0 / d[j] / scale);
  }
  formed_id_ = problem.actuators_id;
  formed_movable_ = movable_;
}

void PeerWlsAllocator::FormBoxQp(const EffectiveProblem& problem) {
  const int n = problem.actuators();
  const Eigen::VectorXd& d = weights_.d();
  // Held actuators (removed, u̲ = ū, or d ≈ 0 as in active-set-wls) stay at u_p clamped into the box.
  movable_.clear();
  residual_ = problem.tau;
  clamped_axis_ = ClampUnrepresentableDemand(problem, residual_);
  if (clamped_axis_ >= 0) clamped_demand_ = residual_[clamped_axis_];
  BoundColumnForces(problem);
  for (int j = 0; j < n; ++j) {
    // W_j = 1/d_j must leave room in double for K_jj = W_j + γ Σ_i w_v,i² b_ij². An actuator
    // whose WLS move from u_p, d_j|B_jᵀλ| ≤ d_j Σ_i |b_ij| γ w_v,i² axis_force_scale_i, is below
    // a rounding of its range is held too: its scaled bounds would pass the peers' "infinity".
    const double range = problem.upper[j] - problem.lower[j];
    const bool movable = problem.free[j] && d[j] > 0.0 && 1.0 / d[j] <= kLargestWeight && range > 0.0 &&
                         d[j] * column_force_bound_[j] > std::numeric_limits<double>::epsilon() * range;
    if (movable) {
      movable_.push_back(j);
      continue;
    }
    u_[j] = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
    if (u_[j] != 0.0) residual_ -= problem.B.col(j) * u_[j];
  }
  const int k = static_cast<int>(movable_.size());
  qp_.same_free_set = movable_ == previous_movable_;
  previous_movable_ = movable_;
  qp_.same_hessian = problem.actuators_id != 0 && problem.actuators_id == formed_id_ && movable_ == formed_movable_;
  if (!qp_.same_hessian) FormHessian(problem);
  qp_.size = k;
  qp_.f.resize(k);
  for (int a = 0; a < k; ++a) qp_.f[a] = -(gradient_offset_[a] + internal::ColumnDot(gradient_map_, a, residual_.data()));
  qp_.lower.resize(k);
  qp_.upper.resize(k);
  qp_.x.resize(k);
  qp_.at_bound.setZero(k);
  for (int a = 0; a < k; ++a) {
    const int j = movable_[a];
    const double scale = qp_.scale[a];
    qp_.lower[a] = problem.lower[j] * scale;
    qp_.upper[a] = problem.upper[j] * scale;
    qp_.x[a] = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]) * scale;
  }
}

// λ = γW_v²(τ − Bu) and g = W(u − u_p) − Bᵀλ, the ½-scaled multipliers of Solution, from u.
void PeerWlsAllocator::WriteMultipliers(const EffectiveProblem& problem, Solution* solution) {
  const Eigen::Index n = problem.B.cols();
  residual_ = problem.tau;
  internal::SubtractProduct(problem.B, u_, residual_.data());
  const AxisVector lambda = residual_.cwiseQuotient(weights_.c());
  const Eigen::VectorXd& d = weights_.d();
  g_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double dot = internal::ColumnDot(problem.B, j, lambda.data());
    g_[j] = d[j] > 0.0 ? (u_[j] - problem.preferred[j]) / d[j] - dot : -dot;
  }
  internal::CopyMultipliers(lambda, g_, d, problem, solution);
}

PeerOutcome PeerWlsAllocator::TimedSolveBox(Solution* solution) noexcept {
  if (!time_solves_) return SolveBox(qp_, solution);
  const auto start = std::chrono::steady_clock::now();
  const PeerOutcome outcome = SolveBox(qp_, solution);
  last_solve_ns_ = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

Status PeerWlsAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  const int n = problem.actuators();
  weights_.Update(problem);
  u_.resize(n);
  FormBoxQp(problem);
  if (!qp_.H.allFinite() || !qp_.f.allFinite()) {
    has_start_ = false;
    solution->SetMessage("the WLS Hessian or gradient is not finite (gamma, weights or B too large)");
    solution->u = u_;
    return Status::kNumericalFailure;
  }
  last_solve_ns_ = 0.0;
  const PeerOutcome outcome = qp_.size > 0 ? TimedSolveBox(solution) : PeerOutcome::kSolved;
  if (outcome == PeerOutcome::kFailed) {
    has_start_ = false;
    formed_id_ = 0;
    for (int j = 0; j < n; ++j) u_[j] = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
    solution->u = u_;
    return Status::kNumericalFailure;
  }
  has_start_ = true;
  // u_j = y_a / S_j, inside the box (an approximate peer, OSQP, may end a rounding outside it),
  // or exactly the bound the peer's working set holds it at.
  for (int a = 0; a < qp_.size; ++a) {
    const int j = movable_[a];
    const signed char side = qp_.at_bound[a];
    u_[j] = side < 0   ? problem.lower[j]
            : side > 0 ? problem.upper[j]
                       : std::clamp(qp_.x[a] / qp_.scale[a], problem.lower[j], problem.upper[j]);
  }
  solution->u = u_;
  if (!u_.allFinite()) return Status::kNumericalFailure;  // allocate() falls back to u_p and says so
  if (outcome == PeerOutcome::kIterationLimit) {
    solution->demand_multiplier.setZero(problem.axes());
    solution->bound_multiplier.setZero(n);
    return Status::kMaxIterations;
  }
  WriteMultipliers(problem, solution);
  if (clamped_axis_ >= 0) {
    solution->diagnostics.clamped_demand_axis = clamped_axis_;
    solution->diagnostics.clamped_demand = clamped_demand_;
  }
  return DemandMet(problem, u_, traits_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
}

}  // namespace ftalloc::peers
