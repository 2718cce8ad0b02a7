#include "ftalloc/fault_weighted_pseudo_inverse.h"

#include <cmath>

#include "product_kernels.h"

namespace ftalloc {

void FaultWeightedPseudoInverse<double>::AddStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u) {
  // u += B⁺ residual with Eigen's GEMV arithmetic (product_kernels.h), as PseudoInverseStep.
  internal::GemvAccumulate(pseudo_inverse_.matrix().data(), u.size(), residual.size(), residual.data(), 1.0,
                           u.data());
}

// The factored pseudo-inverses' convention: the eigenvalue threshold of B W⁻¹ Bᵀ, 1e-10, is
// 1e-5 on singular values of B W^{-1/2}.
FaultWeightedPseudoInverse<float>::FaultWeightedPseudoInverse(double rank_tolerance)
    : pseudo_inverse_(PseudoInverseMethod::kEigen, std::sqrt(rank_tolerance)) {}

void FaultWeightedPseudoInverse<float>::Reserve(Eigen::Index axes, Eigen::Index actuators) {
  pseudo_inverse_.Reserve(axes, actuators);
  step_.resize(actuators);
}

void FaultWeightedPseudoInverse<float>::AddStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u) {
  pseudo_inverse_.Apply(residual, step_);  // in float on the normalised system, back in double
  u += step_;
}

}  // namespace ftalloc
