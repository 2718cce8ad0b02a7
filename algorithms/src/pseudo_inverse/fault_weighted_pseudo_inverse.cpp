#include "ftalloc/fault_weighted_pseudo_inverse.h"

#include <cmath>

namespace ftalloc {

// The factored pseudo-inverses' convention: the eigenvalue threshold of B W⁻¹ Bᵀ, 1e-10, is
// 1e-5 on singular values of B W^{-1/2}.
FaultWeightedPseudoInverse<float>::FaultWeightedPseudoInverse(double rank_tolerance, PseudoInverseMethod method)
    : pseudo_inverse_(method, std::sqrt(rank_tolerance)) {}

void FaultWeightedPseudoInverse<float>::Reserve(Eigen::Index axes, Eigen::Index actuators) {
  pseudo_inverse_.Reserve(axes, actuators);
  step_.resize(actuators);
}

void FaultWeightedPseudoInverse<float>::AddStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u) {
  pseudo_inverse_.Apply(residual, step_);  // in float on the normalised system, back in double
  u += step_;
}

}  // namespace ftalloc
