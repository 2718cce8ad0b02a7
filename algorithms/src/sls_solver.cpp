#include "ftalloc/sls_solver.h"

#include <algorithm>
#include <cmath>

namespace ftalloc {

SlsSolver::SlsSolver(SlsOptions options)
    : options_(options), stage_one_(options.active_set), stage_two_(options.active_set) {}

void SlsSolver::Resize(int axes, int actuators) {
  stage_one_.Resize(axes, actuators);
  stage_two_.Resize(axes, actuators);
  stage_one_inverse_demand_weight_.resize(axes);
  equality_.setZero(axes);
  target_.resize(axes);
  stage_two_target_.resize(axes);
  stage_one_u_.resize(actuators);
  previous_two_u_.resize(actuators);
  stalled_from_.resize(actuators);
  stalled_lower_.resize(actuators);
  stalled_upper_.resize(actuators);
  stalled_preferred_.resize(actuators);
  stage_one_u_.setZero();
  stage_one_state_.setConstant(BoundState::kFree);
  stalled_target_.resize(axes);
  previous_two_state_.resize(actuators);
  normalized_d_.resize(actuators);
  stage_one_state_.resize(actuators);
}

Status SlsSolver::Solve(const Eigen::MatrixXd& B, const Eigen::VectorXd& tau, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred, const Eigen::VectorXd& d_in,
                        const Eigen::VectorXd& demand_weight, double force_scale, Eigen::VectorXd& u,
                        Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations, bool resume) {
  const Eigen::Index m = B.rows();
  // MIN-NORM's minimiser is unchanged by D → D·s; normalising d by its largest entry keeps S
  // clear of a subnormal scale when every d is tiny (d = exp(1 − 1/f) ≈ 1e-310 at f = 0.0014);
  // the multipliers of the normalised problem are s times those of the stated one.
  const double largest_d = d_in.maxCoeff();
  multiplier_scale_ = largest_d > 0.0 ? largest_d : 1.0;
  normalized_d_ = d_in / multiplier_scale_;
  const Eigen::VectorXd& d = normalized_d_;
  double largest_diagonal = 0.0;  // max_i (B D⁻¹ Bᵀ)_ii
  for (Eigen::Index i = 0; i < m; ++i) {
    largest_diagonal = std::max(largest_diagonal, B.row(i).cwiseAbs2().dot(d));
  }
  if (!(largest_diagonal > 0.0)) largest_diagonal = 1.0;  // nothing can move: any ε will do
  const double epsilon = options_.stage_one_regularization * largest_diagonal;
  for (Eigen::Index i = 0; i < m; ++i) {
    stage_one_inverse_demand_weight_[i] = epsilon / (demand_weight[i] * demand_weight[i]);
  }
  int stage_one_iterations = 0, stage_two_iterations = 0;
  stage_two_used_ = false;
  Status status = stage_one_.Solve(B, tau, lower, upper, preferred, d, stage_one_inverse_demand_weight_, u, state,
                                   &stage_one_iterations);
  *iterations = stage_one_iterations;
  stage_one_u_ = u;  // where a warm start resumes, whatever stage 1's status
  stage_one_state_ = state;
  if (status != Status::kExact) return status;

  // Stage 2, when τ looks attainable: the exact MIN-NORM with Bu = τ from stage 1's point and
  // working set. On a degenerate face (B_F without full row rank, τ on the boundary of the
  // attainable set) the equality-constrained subproblems' multipliers are not unique and the
  // method can cycle; then stage 1's answer, within O(ε) of the optimum, is kept.
  target_.noalias() = B * u;
  const double largest_weight = demand_weight.maxCoeff();
  const double miss = (demand_weight.array() * (target_ - tau).array().abs()).maxCoeff();
  // τ* = τ when stage 1 (nearly) met it, else the closest attainable B u₁: stage 2 then picks
  // the least D-norm command among those that produce τ* (SLS's second stage).
  if (miss <= options_.attainable_tolerance * force_scale * largest_weight) target_ = tau;
  // From stage 1's optimum a well-posed stage 2 needs a few changes; more means a stall.
  stage_two_.set_max_iterations(options_.stage_two_max_iterations > 0 ? options_.stage_two_max_iterations
                                                                      : static_cast<int>(B.cols()) + 4);
  // Resuming from the very point where stage 2 stalled last time: it would stall again.
  if (resume && stalled_ && (stalled_from_.array() == u.array()).all() &&
      (stalled_target_.array() == target_.array()).all() && (stalled_lower_.array() == lower.array()).all() &&
      (stalled_upper_.array() == upper.array()).all() && (stalled_preferred_.array() == preferred.array()).all()) {
    return Status::kExact;
  }
  stage_two_target_ = target_;
  // Resuming: the previous stage-2 answer, if it still produces τ* inside the box, is a
  // feasible start much closer to the answer than u₁ (0 changes when nothing changed).
  if (resume && has_previous_two_ && previous_two_u_.size() == u.size()) {
    bool inside = true;
    for (Eigen::Index j = 0; j < u.size() && inside; ++j) {
      inside = previous_two_u_[j] >= lower[j] && previous_two_u_[j] <= upper[j];
    }
    target_.noalias() = B * previous_two_u_;
    const double previous_miss =
        (demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff();
    if (inside && previous_miss <= options_.equality_tolerance * force_scale * largest_weight) {
      u = previous_two_u_;
      state = previous_two_state_;
    }
  }
  status = stage_two_.Solve(B, stage_two_target_, lower, upper, preferred, d, equality_, u, state, &stage_two_iterations);
  *iterations += stage_two_iterations;
  // Stage 2 counts only if it met τ: on an inconsistent system (τ a hair outside the attainable
  // set) its subproblems return least-squares multipliers and a point that is neither MIN-NORM
  // nor SLS.
  target_.noalias() = B * u;
  const double stage_two_miss = (demand_weight.array() * (target_ - stage_two_target_).array().abs()).maxCoeff();
  if (status != Status::kExact || stage_two_miss > options_.equality_tolerance * force_scale * largest_weight) {
    u = stage_one_u_;
    state = stage_one_state_;
    stage_two_used_ = false;
    has_previous_two_ = false;
    stalled_ = true;
    stalled_from_ = u;
    stalled_target_ = stage_two_target_;
    stalled_lower_ = lower;
    stalled_upper_ = upper;
    stalled_preferred_ = preferred;
    return Status::kExact;
  }
  stage_two_used_ = true;
  stalled_ = false;
  previous_two_u_ = u;
  previous_two_state_ = state;
  has_previous_two_ = true;
  return status;
}

}  // namespace ftalloc
