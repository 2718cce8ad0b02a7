// FactoredPseudoInverse's kEigenMatrix: B⁺ = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁺ (eq. 37) formed as an n×m matrix
// in double from the eigen-decomposition of G, cached while B and W⁻¹ compare equal.
#include <algorithm>
#include <cmath>

#include "factored_pseudo_inverse.h"
#include "product_kernels.h"

namespace ftalloc {
namespace {

// Value comparison (−0 == +0, NaN never equal), as (a.array() == b.array()).all() but stopping
// at the first difference and without Eigen's reduction.
bool SameValues(const double* a, const double* b, Eigen::Index count) {
  for (Eigen::Index k = 0; k < count; ++k) {
    if (!(a[k] == b[k])) return false;
  }
  return true;
}

}  // namespace

template <typename Scalar>
bool FactoredPseudoInverse<Scalar>::FactorEigenMatrix(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
  if (cached_ && SameValues(cached_B_.data(), B.data(), B.size()) &&
      cached_weight_.size() == inverse_weight.size() &&
      SameValues(cached_weight_.data(), inverse_weight.data(), inverse_weight.size())) {
    return false;
  }
  cached_B_ = B;
  cached_weight_ = inverse_weight;
  cached_ = true;
  FormEigenMatrix();
  return true;
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FormEigenMatrix() {
  ++factorizations_;
  error_growth_ = 1.0;
  EigenMatrix& f = matrix_;
  const Eigen::MatrixXd& B = cached_B_;
  // B⁺ is unchanged by W⁻¹ → W⁻¹/c, and B⁺(B/s) = s·B⁺(B): normalising both keeps G away from
  // overflow (|B| > 1e154) and from subnormals (ω = exp(1 − 1/f) ≈ 1e-310 at f = 0.0014), where
  // 1/λ would be infinite.
  const double largest_entry = B.cwiseAbs().maxCoeff();
  // Normalise by the largest weight of an actuator that acts (a zero column adds nothing to G).
  double largest_weight = 0.0;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    if (B.col(j).cwiseAbs().maxCoeff() > 0.0) largest_weight = std::max(largest_weight, cached_weight_[j]);
  }
  if (!(largest_weight > 0.0) || !(largest_entry > 0.0)) {
    f.pseudo_inverse.setZero();  // no actuator acts: every direction is lost
    rank_ = 0;
    return;
  }
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    // An actuator with a zero column gets a zero row in B⁺ either way; 0 keeps ω/max finite.
    f.normalized_weight[j] = B.col(j).cwiseAbs().maxCoeff() > 0.0 ? cached_weight_[j] / largest_weight : 0.0;
  }
  f.scaled_B = B / largest_entry;
  f.weighted_B.noalias() = f.scaled_B * f.normalized_weight.asDiagonal();  // B W⁻¹ (normalised)
  f.gram.noalias() = f.weighted_B * f.scaled_B.transpose();               // G = B W⁻¹ Bᵀ
  f.eigen.compute(f.gram);                                               // G = V Λ Vᵀ
  const AxisVector& eigenvalue = f.eigen.eigenvalues();                  // ascending
  const double largest = eigenvalue[eigenvalue.size() - 1];
  rank_ = 0;
  // A direction is kept only where B⁺ can hold it: its entries along eigenvector i are ≤ 1/(√λ_i·s)
  // each and kMaxAxes such add; with subnormal B (1e-309) that overflows (B⁺ infinite, B⁺·0 NaN).
  double smallest_kept = 0.0;
  for (Eigen::Index i = 0; i < eigenvalue.size(); ++i) {
    const bool representable = std::isfinite(kMaxAxes / (std::sqrt(eigenvalue[i]) * largest_entry));
    const bool kept = largest > 0.0 && eigenvalue[i] > rank_tolerance_ * largest &&
                      std::isfinite(1.0 / eigenvalue[i]) && representable;
    f.inverse_eigenvalue[i] = kept ? 1.0 / eigenvalue[i] : 0.0;  // Λ⁺
    if (kept && rank_ == 0) smallest_kept = eigenvalue[i];       // ascending
    rank_ += kept ? 1 : 0;
  }
  if (rank_ > 0) error_growth_ = largest / smallest_kept;  // κ(B W^-1/2)² of the kept part
  f.scaled_vectors.noalias() = f.eigen.eigenvectors() * f.inverse_eigenvalue.asDiagonal();
  f.gram_inverse.noalias() = f.scaled_vectors * f.eigen.eigenvectors().transpose();  // G⁺
  f.pseudo_inverse.noalias() = f.weighted_B.transpose() * f.gram_inverse;  // W⁻¹ Bᵀ G⁺ (eq. 37)
  f.pseudo_inverse /= largest_entry;                                      // undo B/s
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::AddMatrixStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u) const {
  // Eigen's GEMV arithmetic (product_kernels.h), as internal::AddPseudoInverseStep inline.
  internal::GemvAccumulate(matrix_.pseudo_inverse.data(), u.size(), residual.size(), residual.data(), 1.0, u.data());
}

template bool FactoredPseudoInverse<double>::FactorEigenMatrix(const Eigen::MatrixXd&, const Eigen::VectorXd&);
template bool FactoredPseudoInverse<float>::FactorEigenMatrix(const Eigen::MatrixXd&, const Eigen::VectorXd&);
template void FactoredPseudoInverse<double>::FormEigenMatrix();
template void FactoredPseudoInverse<float>::FormEigenMatrix();
template void FactoredPseudoInverse<double>::AddMatrixStep(const Eigen::VectorXd&, Eigen::VectorXd&) const;
template void FactoredPseudoInverse<float>::AddMatrixStep(const Eigen::VectorXd&, Eigen::VectorXd&) const;

}  // namespace ftalloc
