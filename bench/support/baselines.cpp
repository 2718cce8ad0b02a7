#include "baselines.h"

#include <Eigen/QR>

namespace ftalloc::bench {

std::string_view BaselineName(BaselineKind kind) {
  switch (kind) {
    case BaselineKind::kLltFactorSolve: return "llt-factor-solve";
    case BaselineKind::kLltSolveOnly: return "llt-solve-only";
    case BaselineKind::kPinvMatvec: return "pinv-matvec";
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
      u_(problem.actuators()) {
  llt_.compute(hessian_);
}

const double* Baselines::Solve(BaselineKind kind, const Eigen::VectorXd& tau) noexcept {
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
  }
  return u_.data();
}

}  // namespace ftalloc::bench
