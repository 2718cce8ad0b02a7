// The weighted pseudo-inverse B⁺ = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ (eq. 37), cached, and bounded under rank loss.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "ftalloc/problem.h"

namespace ftalloc {

// B⁺ = W⁻¹Bᵀ G⁺, G = B W⁻¹ Bᵀ (m×m) = VΛVᵀ, G⁺ = VΛ⁺Vᵀ with λ_i ≤ rank_tolerance·λ_max as zero:
// eq. 37 at full rank; after rank loss the weighted Moore–Penrose inverse of the remaining
// directions, ‖B⁺‖ ≤ ‖W^{-1/2}‖/√(rank_tolerance·λ_max). W⁻¹ as inverse weights ≥ 0: 0 removes the
// actuator; one below rank_tolerance of the largest cannot keep a direction only it produces.
class WeightedPseudoInverse {
 public:
  // rank_tolerance = 1e-10 on the eigenvalues of G is 1e-5 on the singular values of BW^{-1/2}.
  explicit WeightedPseudoInverse(double rank_tolerance = 1e-10) : rank_tolerance_(rank_tolerance) {}

  // Recomputes B⁺ only when B or inverse_weight differ from those of the last computation;
  // returns true when it did. Allocates only when the sizes change. An allocator that has
  // already called it with the problem of the same EffectiveProblem::actuators_id may skip the
  // call: the comparison would find the same values.
  bool Update(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight);

  // Sizes every buffer for m×n, so that the first Update() of that size allocates nothing.
  void Reserve(Eigen::Index axes, Eigen::Index actuators);

  const Eigen::MatrixXd& matrix() const { return pseudo_inverse_; }  // n×m
  int rank() const { return rank_; }
  // B⁺r is accurate to about ε·error_growth() relative: the kept eigenvalues' spread of G,
  // κ(B W^-1/2)² over the kept directions; 1 when nothing acts.
  double error_growth() const { return error_growth_; }
  long computations() const { return computations_; }  // how often B⁺ was recomputed

 private:
  void Compute();

  double rank_tolerance_;
  Eigen::MatrixXd B_;                    // m×n, the B of the cached B⁺
  Eigen::VectorXd inverse_weight_;       // n, the W⁻¹ of the cached B⁺
  Eigen::MatrixXd scaled_B_;             // m×n, B / max|B|
  Eigen::VectorXd normalized_weight_;    // n, W⁻¹ / max W⁻¹
  Eigen::MatrixXd weighted_B_;           // m×n, B W⁻¹ (normalised)
  AxisMatrix gram_;                      // m×m, G = B W⁻¹ Bᵀ
  Eigen::SelfAdjointEigenSolver<AxisMatrix> eigen_;
  AxisVector inverse_eigenvalue_;        // m, Λ⁺
  AxisMatrix scaled_vectors_;            // m×m, V Λ⁺
  AxisMatrix gram_inverse_;              // m×m, G⁺
  Eigen::MatrixXd pseudo_inverse_;       // n×m, B⁺
  int rank_ = 0;
  double error_growth_ = 1.0;
  long computations_ = 0;
  bool valid_ = false;
};

}  // namespace ftalloc
