#include "baselines.h"

#include <Eigen/QR>

namespace ftalloc::bench {

std::string_view BaselineName(BaselineKind kind) {
  switch (kind) {
    case BaselineKind::kLltFactorSolve: return "llt-factor-solve";
    case BaselineKind::kLltSolveOnly: return "llt-solve-only";
    case BaselineKind::kPinvMatvec: return "pinv-matvec";
    case BaselineKind::kLltFormFactorSolve: return "llt-form-factor-solve";
  }
  return "unknown";
}

Baselines::Baselines(const Problem& problem)
    : B_(problem.B),
      gamma_(problem.gamma),
      hessian_(2.0 * (problem.gamma * problem.B.transpose() * problem.B +
                      Eigen::MatrixXd::Identity(problem.actuators(), problem.actuators()))),
      llt_(problem.actuators()),
      pseudo_inverse_(problem.B.completeOrthogonalDecomposition().pseudoInverse()),
      gradient_(problem.actuators()),
      u_(problem.actuators()),
      weighted_(problem.axes(), problem.actuators()),
      formed_(problem.actuators(), problem.actuators()),
      weighted_tau_(problem.axes()),
      formed_llt_(problem.actuators()) {
  llt_.compute(hessian_);
}

const double* Baselines::Solve(BaselineKind kind, const Problem& problem) noexcept {
  return kind == BaselineKind::kLltFormFactorSolve ? FormFactorSolve(problem) : SolveFixed(kind, problem.tau);
}

const double* Baselines::FormFactorSolve(const Problem& problem) noexcept {
  const double two_gamma = 2.0 * problem.gamma;
  weighted_ = problem.B;
  weighted_tau_ = problem.tau;
  if (problem.demand_weight.size() != 0) {
    weighted_ = problem.demand_weight.asDiagonal() * problem.B;
    weighted_tau_ = problem.demand_weight.array().square() * problem.tau.array();
  }
  formed_.noalias() = two_gamma * weighted_.transpose() * weighted_;  // 2γBᵀW_v²B
  if (problem.actuator_weight.size() != 0) {
    formed_.diagonal() += 2.0 * problem.actuator_weight.array().square().matrix();  // + 2W_u²
  } else {
    formed_.diagonal().array() += 2.0;
  }
  formed_llt_.compute(formed_);
  u_.noalias() = two_gamma * problem.B.transpose() * weighted_tau_;  // g = 2γBᵀW_v²τ
  formed_llt_.solveInPlace(u_);
  return u_.data();
}

const double* Baselines::SolveFixed(BaselineKind kind, const Eigen::VectorXd& tau) noexcept {
  switch (kind) {
    case BaselineKind::kLltFactorSolve:
      llt_.compute(hessian_);
      [[fallthrough]];
    case BaselineKind::kLltSolveOnly:
      gradient_.noalias() = B_.transpose() * tau;
      gradient_ *= 2.0 * gamma_;  // g = 2γBᵀτ
      u_ = gradient_;
      llt_.solveInPlace(u_);  // u = H⁻¹g
      break;
    case BaselineKind::kPinvMatvec:
      u_.noalias() = pseudo_inverse_ * tau;  // u = B⁺τ
      break;
    case BaselineKind::kLltFormFactorSolve:
      break;  // Solve() forms it from the problem
  }
  return u_.data();
}

}  // namespace ftalloc::bench
