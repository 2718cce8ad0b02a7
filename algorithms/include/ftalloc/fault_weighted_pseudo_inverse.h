// The fault-weighted pseudo-inverse of eq. 37, B⁺ = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹, in a chosen scalar, for the
// allocators that apply it to their own residuals (clipped, eq. 38; redistributed).
//   double: WeightedPseudoInverse's n×m matrix (cached while B and W⁻¹ stay), Eigen's GEMV arithmetic.
//   float:  FactoredPseudoInverse<float>, kEigen by default (Gram floor √(64 ε_f) = 2.8e-3 drops
//           σ < σ_max/357); kCod keeps what double keeps (floor 64 ε_f, below 1e-5): the
//           redistribution's later passes. See docs/float32.md, 'The pseudo-inverses in float'.
// Allocation-free after Reserve() / the first Update() of a size.
#pragma once

#include <Eigen/Core>

#include "ftalloc/factored_pseudo_inverse.h"
#include "ftalloc/weighted_pseudo_inverse.h"

namespace ftalloc {

template <typename Scalar>
class FaultWeightedPseudoInverse;

template <>
class FaultWeightedPseudoInverse<double> {
 public:
  // rank_tolerance: on the eigenvalues of B W⁻¹ Bᵀ (PseudoInverseOptions::rank_tolerance).
  explicit FaultWeightedPseudoInverse(double rank_tolerance) : pseudo_inverse_(rank_tolerance) {}
  void Reserve(Eigen::Index axes, Eigen::Index actuators) { pseudo_inverse_.Reserve(axes, actuators); }
  // Recomputes B⁺ when B or W⁻¹ differ from those of the last computation.
  void Update(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
    pseudo_inverse_.Update(B, inverse_weight);
  }
  // B⁺ (n×m): the allocators apply it inline, u += B⁺ residual with Eigen's GEMV arithmetic
  // (internal::AddFaultWeightedStep, src/fault_weighted_step.h).
  const Eigen::MatrixXd& matrix() const { return pseudo_inverse_.matrix(); }
  int rank() const { return pseudo_inverse_.rank(); }
  // B⁺r is accurate to about ε·error_growth() relative (κ² of B W^-1/2: the normal equations).
  double error_growth() const { return pseudo_inverse_.error_growth(); }

 private:
  WeightedPseudoInverse pseudo_inverse_;
};

template <>
class FaultWeightedPseudoInverse<float> {
 public:
  // rank_tolerance: on the eigenvalues of B W⁻¹ Bᵀ, as for double (sqrt of it on singular values).
  // method: how B⁺ is factored (factored_pseudo_inverse.h); kEigen unless said otherwise.
  explicit FaultWeightedPseudoInverse(double rank_tolerance, PseudoInverseMethod method = PseudoInverseMethod::kEigen);
  void Reserve(Eigen::Index axes, Eigen::Index actuators);
  // Factors B W⁻¹ on every call (the caller skips it for the same actuators' id).
  void Update(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
    pseudo_inverse_.Factor(B, inverse_weight);
  }
  // u += B⁺ residual (residual: m, units of τ; u: n, command units), in float on the
  // normalised system, the step converted back.
  void AddStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u);
  int rank() const { return pseudo_inverse_.rank(); }
  // B⁺r is accurate to about ε_f·error_growth() relative (κ or κ², by the method).
  double error_growth() const { return pseudo_inverse_.error_growth(); }
  double threshold() const { return pseudo_inverse_.threshold(); }  // δ on singular values in use

 private:
  FactoredPseudoInverse<float> pseudo_inverse_;
  Eigen::VectorXd step_;  // n, B⁺ residual in double
};

}  // namespace ftalloc
