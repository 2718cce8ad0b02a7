// u = start + B⁺ r for the pseudo-inverse core, and r = τ − B·start. Internal to ftalloc::algorithms.
#pragma once

#include "factored_pseudo_inverse.h"
#include "product_kernels.h"

namespace ftalloc::internal {

// u = start + B⁺ r (u may be start). kEigenMatrix: the cached n×m B⁺ times r with Eigen's GEMV
// arithmetic, inline in the per-cycle path (an out-of-line call cost the redistributed
// pseudo-inverse 2 % of its instructions per solve). The factored methods: their solve in Scalar.
template <typename Scalar>
inline void AddPseudoInverseStep(FactoredPseudoInverse<Scalar>& pseudo_inverse, const Eigen::VectorXd& start,
                                 const Eigen::VectorXd& residual, Eigen::VectorXd& u) {
  if (pseudo_inverse.method() == PseudoInverseMethod::kEigenMatrix) {
    if (&u != &start) u = start;
    GemvAccumulate(pseudo_inverse.matrix().data(), u.size(), residual.size(), residual.data(), 1.0, u.data());
  } else {
    pseudo_inverse.Step(start, residual, u);
  }
}

// residual ← τ − B·start with Eigen's GEMV arithmetic (product_kernels.h); B validated finite.
inline void DemandResidual(const EffectiveProblem& problem, const Eigen::VectorXd& start, Eigen::VectorXd& residual) {
  residual = problem.tau;
  GemvAccumulate(problem.B.data(), problem.axes(), problem.actuators(), start.data(), -1.0, residual.data(),
                 /*finite_matrix=*/true);
}

}  // namespace ftalloc::internal
