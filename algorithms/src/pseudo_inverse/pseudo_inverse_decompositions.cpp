// FactoredPseudoInverse's decompositions of A = (B/s)·D and their solves A⁺r: SVD, COD,
// eigen and pivoted Cholesky (kPrecomputed forms D·A⁺ from the SVD's). Each is reached only
// through its method's Operations (factored_pseudo_inverse.cpp).
#include <algorithm>
#include <cmath>

#include "factored_pseudo_inverse.h"
#include "householder_kernels.h"

namespace ftalloc {
namespace {

// x ← (C Cᵀ)⁻¹ x, C the lower triangle of `factor` (k×k).
template <typename Matrix, typename Vector>
void CholeskySolve(const Matrix& factor, Vector& x) {
  const Eigen::Index k = factor.rows();
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index p = 0; p < i; ++p) x[i] -= factor(i, p) * x[p];
    x[i] /= factor(i, i);
  }
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    for (Eigen::Index p = i + 1; p < k; ++p) x[i] -= factor(p, i) * x[p];
    x[i] /= factor(i, i);
  }
}

}  // namespace

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::LoadTransposeForQr() {
  const Eigen::Index n = A_.cols();
  qr_.topRows(n) = A_.transpose();
  qr_.bottomRows(qr_.rows() - n).setZero();
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FactorSvd() {
  const Eigen::Index m = A_.rows();
  LoadTransposeForQr();                                   // Aᵀ, n×m (padded)
  internal::HouseholderQrInPlace(qr_, hcoeff_, nullptr);  // Aᵀ = Q R
  small_.setZero(m, m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i <= j; ++i) small_(i, j) = qr_(i, j);  // R
  svd_.compute(small_, Eigen::ComputeFullU | Eigen::ComputeFullV);  // R = U Σ Vᵀ
  const auto& sigma = svd_.singularValues();                        // descending
  for (Eigen::Index i = 0; i < m; ++i) {
    const bool kept = sigma[0] > Scalar(0) && static_cast<double>(sigma[i]) > threshold_ * static_cast<double>(sigma[0]) &&
                      Representable(static_cast<double>(sigma[i]));
    inverse_sigma_[i] = kept ? Scalar(1) / sigma[i] : Scalar(0);    // Σ⁺
    if (kept) {
      ++rank_;
    } else {  // A = V Σ Uᵀ Qᵀ: the dropped direction in axis space is column i of V
      Eigen::Index axis = 0;
      svd_.matrixV().col(i).cwiseAbs().maxCoeff(&axis);
      if (axis < 64) dropped_axes_ |= std::uint64_t{1} << axis;
    }
  }
  if (rank_ > 0) error_growth_ = static_cast<double>(sigma[0]) / static_cast<double>(sigma[rank_ - 1]);
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FactorCod() {
  const Eigen::Index m = A_.rows();
  LoadTransposeForQr();
  internal::HouseholderQrInPlace(qr_, hcoeff_, permutation_.data());  // Aᵀ Π = Q R
  const double largest = std::abs(static_cast<double>(qr_(0, 0)));
  Eigen::Index k = 0;
  while (k < m && largest > 0.0 && std::abs(static_cast<double>(qr_(k, k))) > threshold_ * largest &&
         Representable(std::abs(static_cast<double>(qr_(k, k))))) {
    ++k;
  }
  rank_ = static_cast<int>(k);
  if (k > 0) error_growth_ = largest / std::abs(static_cast<double>(qr_(k - 1, k - 1)));
  for (Eigen::Index a = k; a < m; ++a) dropped_axes_ |= std::uint64_t{1} << permutation_[static_cast<std::size_t>(a)];
  // L = [R11 R12]ᵀ (m×k), then L = Z [T; 0].
  small_.resize(m, k);
  for (Eigen::Index b = 0; b < k; ++b)
    for (Eigen::Index a = 0; a < m; ++a) small_(a, b) = a >= b ? qr_(b, a) : Scalar(0);
  small_hcoeff_.resize(k);
  internal::HouseholderQrInPlace(small_, small_hcoeff_, nullptr);
}

namespace {

// gram ← G = A Aᵀ, the matrix of the normal equations of eq. 37.
template <typename Scalar>
void FormGram(const typename FactoredPseudoInverse<Scalar>::Matrix& A,
              typename FactoredPseudoInverse<Scalar>::SmallMatrix& gram) {
  const Eigen::Index m = A.rows(), n = A.cols();
  gram.resize(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      Scalar sum(0);
      for (Eigen::Index c = 0; c < n; ++c) sum += A(i, c) * A(j, c);
      gram(i, j) = gram(j, i) = sum;
    }
  }
}

}  // namespace

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FactorEigen() {
  const Eigen::Index m = A_.rows();
  FormGram<Scalar>(A_, small_);
  eigen_.compute(small_);                                  // G = V Λ Vᵀ
  const auto& eigenvalue = eigen_.eigenvalues();           // ascending
  const double largest = static_cast<double>(eigenvalue[m - 1]);
  for (Eigen::Index i = 0; i < m; ++i) {
    const bool kept = largest > 0.0 && static_cast<double>(eigenvalue[i]) > threshold_ * threshold_ * largest &&
                      Representable(std::sqrt(static_cast<double>(eigenvalue[i])));
    inverse_eigenvalue_[i] = kept ? Scalar(1) / eigenvalue[i] : Scalar(0);  // Λ⁺
    if (kept) {
      ++rank_;
    } else {
      Eigen::Index axis = 0;
      eigen_.eigenvectors().col(i).cwiseAbs().maxCoeff(&axis);
      dropped_axes_ |= std::uint64_t{1} << axis;
    }
  }
  if (rank_ > 0) error_growth_ = largest / static_cast<double>(eigenvalue[m - rank_]);  // κ(A)²
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FactorCholesky() {
  const Eigen::Index m = A_.rows();
  FormGram<Scalar>(A_, small_);
  for (Eigen::Index a = 0; a < m; ++a) permutation_[static_cast<std::size_t>(a)] = static_cast<int>(a);
  const double largest = static_cast<double>(small_.diagonal().maxCoeff());
  const double stop = threshold_ * threshold_ * largest;  // pivots are σ²-like
  Eigen::Index k = 0;
  for (; k < m; ++k) {
    Eigen::Index p = k;  // largest remaining diagonal of the Schur complement
    for (Eigen::Index i = k + 1; i < m; ++i)
      if (small_(i, i) > small_(p, p)) p = i;
    if (!(static_cast<double>(small_(p, p)) > stop) || !Representable(std::sqrt(static_cast<double>(small_(p, p))))) break;
    if (p != k) {  // symmetric swap of axes k and p
      small_.row(k).swap(small_.row(p));
      small_.col(k).swap(small_.col(p));
      std::swap(permutation_[static_cast<std::size_t>(k)], permutation_[static_cast<std::size_t>(p)]);
    }
    small_(k, k) = std::sqrt(small_(k, k));
    for (Eigen::Index i = k + 1; i < m; ++i) small_(i, k) /= small_(k, k);
    for (Eigen::Index j = k + 1; j < m; ++j)
      for (Eigen::Index i = j; i < m; ++i) small_(i, j) = small_(j, i) = small_(i, j) - small_(i, k) * small_(j, k);
  }
  rank_ = static_cast<int>(k);
  if (k > 0) {  // L's pivots are σ-like: their squared ratio estimates κ(A)² = κ(G)
    const double ratio = static_cast<double>(small_(0, 0)) / static_cast<double>(small_(k - 1, k - 1));
    error_growth_ = ratio * ratio;
  }
  for (Eigen::Index a = k; a < m; ++a) dropped_axes_ |= std::uint64_t{1} << permutation_[static_cast<std::size_t>(a)];
  if (k == m || k == 0) return;
  // Rank k < m: Π G Πᵀ ≈ L Lᵀ with L (m×k) the first k columns, whose pseudo-inverse is
  // L (LᵀL)⁻² Lᵀ; LᵀL (k×k, SPD) is factored by plain Cholesky into factor_gram_.
  factor_gram_.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      Scalar sum(0);
      for (Eigen::Index a = i; a < m; ++a) sum += small_(a, i) * small_(a, j);  // L(a, j) = 0 for a < j ≤ i
      factor_gram_(i, j) = factor_gram_(j, i) = sum;
    }
  }
  for (Eigen::Index j = 0; j < k; ++j) {  // LᵀL = C Cᵀ, C in the lower triangle
    for (Eigen::Index p = 0; p < j; ++p) factor_gram_(j, j) -= factor_gram_(j, p) * factor_gram_(j, p);
    factor_gram_(j, j) = std::sqrt(factor_gram_(j, j));
    for (Eigen::Index i = j + 1; i < k; ++i) {
      for (Eigen::Index p = 0; p < j; ++p) factor_gram_(i, j) -= factor_gram_(i, p) * factor_gram_(j, p);
      factor_gram_(i, j) /= factor_gram_(j, j);
    }
  }
}

// A⁺ r = Q U Σ⁺ Vᵀ r
template <typename Scalar>
void FactoredPseudoInverse<Scalar>::SolveSvd(const SmallVector& r, Vector& x) const {
  const Eigen::Index m = A_.rows();
  SmallVector y(m);
  y.noalias() = svd_.matrixV().transpose() * r;
  y.array() *= inverse_sigma_.array();
  x.setZero(qr_.rows());
  x.head(m).noalias() = svd_.matrixU() * y;
  internal::ApplyQ(qr_, hcoeff_, x);
}

// A⁺ r = Q₁ T⁻¹ Zᵀ Πᵀ r
template <typename Scalar>
void FactoredPseudoInverse<Scalar>::SolveCod(const SmallVector& r, Vector& x) const {
  const Eigen::Index m = A_.rows();
  const Eigen::Index k = rank_;
  SmallVector y(m);
  for (Eigen::Index a = 0; a < m; ++a) y[a] = r[permutation_[static_cast<std::size_t>(a)]];
  internal::ApplyQTranspose(small_, small_hcoeff_, y);
  for (Eigen::Index i = k - 1; i >= 0; --i) {  // T z = (Zᵀ Πᵀ r)_{1:k}
    Scalar sum = y[i];
    for (Eigen::Index j = i + 1; j < k; ++j) sum -= small_(i, j) * y[j];
    y[i] = sum / small_(i, i);
  }
  x.setZero(qr_.rows());
  x.head(k) = y.head(k);
  internal::ApplyQ(qr_, hcoeff_, x);
}

// A⁺ r = Aᵀ V Λ⁺ Vᵀ r
template <typename Scalar>
void FactoredPseudoInverse<Scalar>::SolveEigen(const SmallVector& r, Vector& x) const {
  const Eigen::Index m = A_.rows(), n = A_.cols();
  SmallVector y(m);
  y.noalias() = eigen_.eigenvectors().transpose() * r;
  y.array() *= inverse_eigenvalue_.array();
  SmallVector v(m);
  v.noalias() = eigen_.eigenvectors() * y;
  for (Eigen::Index j = 0; j < n; ++j) x[j] = A_.col(j).dot(v);
}

// A⁺ r = Aᵀ G⁺ r, G⁺ = Πᵀ (L Lᵀ)⁺ Π
template <typename Scalar>
void FactoredPseudoInverse<Scalar>::SolveCholesky(const SmallVector& r, Vector& x) const {
  const Eigen::Index m = A_.rows(), n = A_.cols();
  const Eigen::Index k = rank_;
  SmallVector y(m);
  for (Eigen::Index a = 0; a < m; ++a) y[a] = r[permutation_[static_cast<std::size_t>(a)]];
  SmallVector v = SmallVector::Zero(m);
  if (k < m) {  // (L Lᵀ)⁺ y = L (LᵀL)⁻² Lᵀ y, LᵀL = C Cᵀ
    SmallVector w(k);
    for (Eigen::Index j = 0; j < k; ++j) {  // Lᵀ y
      Scalar sum(0);
      for (Eigen::Index a = j; a < m; ++a) sum += small_(a, j) * y[a];
      w[j] = sum;
    }
    for (int pass = 0; pass < 2; ++pass) CholeskySolve(factor_gram_, w);  // (LᵀL)⁻² Lᵀ y
    for (Eigen::Index a = 0; a < m; ++a) {  // L w
      Scalar sum(0);
      for (Eigen::Index j = 0; j <= std::min<Eigen::Index>(a, k - 1); ++j) sum += small_(a, j) * w[j];
      v[permutation_[static_cast<std::size_t>(a)]] = sum;
    }
    for (Eigen::Index j = 0; j < n; ++j) x[j] = A_.col(j).dot(v);  // Aᵀ v
    return;
  }
  for (Eigen::Index i = 0; i < k; ++i) {  // L w = y
    Scalar sum = y[i];
    for (Eigen::Index p = 0; p < i; ++p) sum -= small_(i, p) * y[p];
    y[i] = sum / small_(i, i);
  }
  for (Eigen::Index i = k - 1; i >= 0; --i) {  // Lᵀ z = w
    Scalar sum = y[i];
    for (Eigen::Index p = i + 1; p < k; ++p) sum -= small_(p, i) * y[p];
    y[i] = sum / small_(i, i);
  }
  for (Eigen::Index a = 0; a < k; ++a) v[permutation_[static_cast<std::size_t>(a)]] = y[a];
  for (Eigen::Index j = 0; j < n; ++j) x[j] = A_.col(j).dot(v);  // Aᵀ v
}

#define FTALLOC_DECOMPOSITIONS(Scalar)                                                    \
  template void FactoredPseudoInverse<Scalar>::LoadTransposeForQr();                      \
  template void FactoredPseudoInverse<Scalar>::FactorSvd();                               \
  template void FactoredPseudoInverse<Scalar>::FactorCod();                               \
  template void FactoredPseudoInverse<Scalar>::FactorCholesky();                          \
  template void FactoredPseudoInverse<Scalar>::FactorEigen();                             \
  template void FactoredPseudoInverse<Scalar>::SolveSvd(const SmallVector&, Vector&) const; \
  template void FactoredPseudoInverse<Scalar>::SolveCod(const SmallVector&, Vector&) const; \
  template void FactoredPseudoInverse<Scalar>::SolveEigen(const SmallVector&, Vector&) const; \
  template void FactoredPseudoInverse<Scalar>::SolveCholesky(const SmallVector&, Vector&) const;
FTALLOC_DECOMPOSITIONS(double)
FTALLOC_DECOMPOSITIONS(float)
#undef FTALLOC_DECOMPOSITIONS

}  // namespace ftalloc
