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
  stage_one_u_.resize(actuators);
  normalized_d_.resize(actuators);
  stage_one_state_.resize(actuators);
}

Status SlsSolver::Solve(const Eigen::MatrixXd& B, const Eigen::VectorXd& tau, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred, const Eigen::VectorXd& d_in,
                        const Eigen::VectorXd& demand_weight, double force_scale, Eigen::VectorXd& u,
                        Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state, int* iterations) {
  const Eigen::Index m = B.rows();
  // MIN-NORM's minimiser is unchanged by D → D·s; normalising d keeps S clear of subnormals
  // (d = exp(1 − 1/f) ≈ 1e-310 at f = 0.0014).
  const double largest_d = d_in.maxCoeff();
  if (largest_d > 0.0) {
    normalized_d_ = d_in / largest_d;
  } else {
    normalized_d_ = d_in;
  }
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
  if (status != Status::kExact) return status;

  // Stage 2, when τ looks attainable: the exact MIN-NORM with Bu = τ from stage 1's point and
  // working set. On a degenerate face (B_F without full row rank, τ on the boundary of the
  // attainable set) the equality-constrained subproblems' multipliers are not unique and the
  // method can cycle; then stage 1's answer, within O(ε) of the optimum, is kept.
  target_.noalias() = B * u;
  const double largest_weight = demand_weight.maxCoeff();
  const double miss = (demand_weight.array() * (target_ - tau).array().abs()).maxCoeff();
  if (miss > options_.attainable_tolerance * force_scale * largest_weight) return status;  // SLS: stage 1
  stage_one_u_ = u;
  stage_one_state_ = state;
  // From stage 1's optimum a well-posed stage 2 needs a few changes; more means a stall.
  stage_two_.set_max_iterations(options_.stage_two_max_iterations > 0 ? options_.stage_two_max_iterations
                                                                      : static_cast<int>(B.cols()) + 4);
  status = stage_two_.Solve(B, tau, lower, upper, preferred, d, equality_, u, state, &stage_two_iterations);
  *iterations += stage_two_iterations;
  if (status != Status::kExact) {
    u = stage_one_u_;
    state = stage_one_state_;
    stage_two_used_ = false;
    return Status::kExact;
  }
  stage_two_used_ = true;
  return status;
}

}  // namespace ftalloc
