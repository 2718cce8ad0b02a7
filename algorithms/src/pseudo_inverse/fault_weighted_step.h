// u += B⁺ r for FaultWeightedPseudoInverse<Scalar>. Internal to ftalloc::algorithms.
#pragma once

#include <type_traits>

#include "ftalloc/fault_weighted_pseudo_inverse.h"
#include "product_kernels.h"

namespace ftalloc::internal {

// Double: the cached n×m B⁺ times r with Eigen's GEMV arithmetic, inline in the per-cycle path
// (an out-of-line call cost the redistributed pseudo-inverse 2 % of its instructions per solve,
// the gate's limit). Float: the factored float solve (FaultWeightedPseudoInverse<float>).
template <typename Scalar>
inline void AddFaultWeightedStep(FaultWeightedPseudoInverse<Scalar>& pseudo_inverse, const Eigen::VectorXd& residual,
                                 Eigen::VectorXd& u) {
  if constexpr (std::is_same_v<Scalar, double>) {
    GemvAccumulate(pseudo_inverse.matrix().data(), u.size(), residual.size(), residual.data(), 1.0, u.data());
  } else {
    pseudo_inverse.AddStep(residual, u);
  }
}

}  // namespace ftalloc::internal
