// u += B⁺ r for the pseudo-inverse core. Internal to ftalloc::algorithms.
#pragma once

#include "ftalloc/factored_pseudo_inverse.h"
#include "product_kernels.h"

namespace ftalloc::internal {

// kEigenMatrix: the cached n×m B⁺ times r with Eigen's GEMV arithmetic, inline in the per-cycle
// path (an out-of-line call cost the redistributed pseudo-inverse 2 % of its instructions per
// solve). The factored methods: their solve in Scalar (FactoredPseudoInverse::AddStep).
template <typename Scalar>
inline void AddPseudoInverseStep(FactoredPseudoInverse<Scalar>& pseudo_inverse, const Eigen::VectorXd& residual,
                                 Eigen::VectorXd& u) {
  if (pseudo_inverse.method() == PseudoInverseMethod::kEigenMatrix) {
    GemvAccumulate(pseudo_inverse.matrix().data(), u.size(), residual.size(), residual.data(), 1.0, u.data());
  } else {
    pseudo_inverse.AddStep(residual, u);
  }
}

// residual ← τ − B·start with Eigen's GEMV arithmetic (product_kernels.h); B validated finite.
inline void DemandResidual(const EffectiveProblem& problem, const Eigen::VectorXd& start, Eigen::VectorXd& residual) {
  residual = problem.tau;
  GemvAccumulate(problem.B.data(), problem.axes(), problem.actuators(), start.data(), -1.0, residual.data(),
                 /*finite_matrix=*/true);
}

}  // namespace ftalloc::internal
