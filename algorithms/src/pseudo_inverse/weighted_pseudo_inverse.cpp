#include "ftalloc/weighted_pseudo_inverse.h"

#include <algorithm>
#include <cmath>

namespace ftalloc {

void WeightedPseudoInverse::Reserve(Eigen::Index m, Eigen::Index n) {
  if (B_.rows() == m && B_.cols() == n) return;
  B_.resize(m, n);
  inverse_weight_.resize(n);
  scaled_B_.resize(m, n);
  normalized_weight_.resize(n);
  weighted_B_.resize(m, n);
  gram_.resize(m, m);
  inverse_eigenvalue_.resize(m);
  scaled_vectors_.resize(m, m);
  gram_inverse_.resize(m, m);
  pseudo_inverse_.resize(n, m);
  valid_ = false;
}

bool WeightedPseudoInverse::Update(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
  const bool same_size = B_.rows() == B.rows() && B_.cols() == B.cols();
  // Value comparison (−0 == +0, NaN never equal), as (B_.array() == B.array()).all() but
  // stopping at the first difference and without Eigen's reduction.
  const auto equal = [](const double* a, const double* b, Eigen::Index count) {
    for (Eigen::Index k = 0; k < count; ++k) {
      if (!(a[k] == b[k])) return false;
    }
    return true;
  };
  if (valid_ && same_size && equal(B_.data(), B.data(), B.size()) &&
      inverse_weight_.size() == inverse_weight.size() &&
      equal(inverse_weight_.data(), inverse_weight.data(), inverse_weight.size())) {
    return false;
  }
  if (!same_size) {
    Reserve(B.rows(), B.cols());
    valid_ = false;
  }
  B_ = B;
  inverse_weight_ = inverse_weight;
  Compute();
  return true;
}

void WeightedPseudoInverse::Compute() {
  ++computations_;
  valid_ = true;
  error_growth_ = 1.0;
  // B⁺ is unchanged by W⁻¹ → W⁻¹/c, and B⁺(B/s) = s·B⁺(B): normalising both keeps G away from
  // overflow (|B| > 1e154) and from subnormals (ω = exp(1 − 1/f) ≈ 1e-310 at f = 0.0014), where
  // 1/λ would be infinite.
  const double largest_entry = B_.cwiseAbs().maxCoeff();
  // Normalise by the largest weight of an actuator that acts (a zero column adds nothing to G).
  double largest_weight = 0.0;
  for (Eigen::Index j = 0; j < B_.cols(); ++j) {
    if (B_.col(j).cwiseAbs().maxCoeff() > 0.0) largest_weight = std::max(largest_weight, inverse_weight_[j]);
  }
  if (!(largest_weight > 0.0) || !(largest_entry > 0.0)) {
    pseudo_inverse_.setZero();  // no actuator acts: every direction is lost
    rank_ = 0;
    return;
  }
  for (Eigen::Index j = 0; j < B_.cols(); ++j) {
    // An actuator with a zero column gets a zero row in B⁺ either way; 0 keeps ω/max finite.
    normalized_weight_[j] = B_.col(j).cwiseAbs().maxCoeff() > 0.0 ? inverse_weight_[j] / largest_weight : 0.0;
  }
  scaled_B_ = B_ / largest_entry;
  weighted_B_.noalias() = scaled_B_ * normalized_weight_.asDiagonal();  // B W⁻¹ (normalised)
  gram_.noalias() = weighted_B_ * scaled_B_.transpose();               // G = B W⁻¹ Bᵀ
  eigen_.compute(gram_);                                               // G = V Λ Vᵀ
  const AxisVector& eigenvalue = eigen_.eigenvalues();             // ascending
  const double largest = eigenvalue[eigenvalue.size() - 1];
  rank_ = 0;
  // A direction is kept only where B⁺ can hold it: its entries along eigenvector i are ≤ 1/(√λ_i·s)
  // each and kMaxAxes such add. With subnormal B (1e-309) that overflows (B⁺ infinite, B⁺·0 NaN),
  // so the direction is lost as one below the rank tolerance is.
  double smallest_kept = 0.0;
  for (Eigen::Index i = 0; i < eigenvalue.size(); ++i) {
    const bool representable = std::isfinite(kMaxAxes / (std::sqrt(eigenvalue[i]) * largest_entry));
    const bool kept = largest > 0.0 && eigenvalue[i] > rank_tolerance_ * largest &&
                      std::isfinite(1.0 / eigenvalue[i]) && representable;
    inverse_eigenvalue_[i] = kept ? 1.0 / eigenvalue[i] : 0.0;         // Λ⁺
    if (kept && rank_ == 0) smallest_kept = eigenvalue[i];             // ascending
    rank_ += kept ? 1 : 0;
  }
  if (rank_ > 0) error_growth_ = largest / smallest_kept;  // κ(B W^-1/2)² of the kept part
  scaled_vectors_.noalias() = eigen_.eigenvectors() * inverse_eigenvalue_.asDiagonal();
  gram_inverse_.noalias() = scaled_vectors_ * eigen_.eigenvectors().transpose();  // G⁺
  pseudo_inverse_.noalias() = weighted_B_.transpose() * gram_inverse_;  // W⁻¹ Bᵀ G⁺ (eq. 37)
  pseudo_inverse_ /= largest_entry;                                     // undo B/s
}

}  // namespace ftalloc
