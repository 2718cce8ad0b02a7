#include "factored_pseudo_inverse.h"

#include <algorithm>
#include <cmath>

#include "householder_kernels.h"
#include "small_kernels.h"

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

std::string_view ToString(PseudoInverseMethod method) noexcept {
  switch (method) {
    case PseudoInverseMethod::kSvd: return "svd";
    case PseudoInverseMethod::kCod: return "cod";
    case PseudoInverseMethod::kCholesky: return "cholesky";
    case PseudoInverseMethod::kPrecomputed: return "precomputed";
    case PseudoInverseMethod::kEigen: return "eigen";
    case PseudoInverseMethod::kEigenMatrix: return "eigen-matrix";
  }
  return "unknown";
}

double RankThreshold(PseudoInverseMethod method, double requested, double epsilon) noexcept {
  if (method == PseudoInverseMethod::kEigenMatrix) return requested;
  const bool gram = method == PseudoInverseMethod::kCholesky || method == PseudoInverseMethod::kEigen;
  const double floor = gram ? std::sqrt(64.0 * epsilon) : 64.0 * epsilon;
  return std::max(requested, floor);
}

template <typename Scalar>
FactoredPseudoInverse<Scalar>::FactoredPseudoInverse(PseudoInverseMethod method, double rank_tolerance)
    : method_(method),
      rank_tolerance_(rank_tolerance),
      threshold_(RankThreshold(method, std::sqrt(rank_tolerance), Eigen::NumTraits<Scalar>::epsilon())) {}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::Reserve(Eigen::Index m, Eigen::Index n) {
  if (A_.rows() == m && A_.cols() == n) return;
  A_.resize(m, n);
  root_weight_.resize(n);
  // Aᵀ padded with zero rows to at least m (fewer actuators than axes): Householder QR needs
  // rows ≥ columns, and [A 0]⁺ = [A⁺; 0], so the padding changes nothing but the shape.
  qr_.resize(std::max(n, m), m);
  hcoeff_.resize(m);
  inverse_sigma_.resize(m);
  inverse_eigenvalue_.resize(m);
  small_.resize(m, m);
  small_hcoeff_.resize(m);
  x_.resize(std::max(n, m));
  step_.resize(n);
  if (method_ == PseudoInverseMethod::kPrecomputed || method_ == PseudoInverseMethod::kEigenMatrix) {
    cached_B_.resize(m, n);
    cached_weight_.resize(n);
  }
  if (method_ == PseudoInverseMethod::kPrecomputed) precomputed_.resize(n, m);
  if (method_ == PseudoInverseMethod::kEigenMatrix) {
    matrix_.scaled_B.resize(m, n);
    matrix_.normalized_weight.resize(n);
    matrix_.weighted_B.resize(m, n);
    matrix_.gram.resize(m, m);
    matrix_.inverse_eigenvalue.resize(m);
    matrix_.scaled_vectors.resize(m, m);
    matrix_.gram_inverse.resize(m, m);
    matrix_.pseudo_inverse.resize(n, m);
  }
  cached_ = false;
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::Load(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
  const Eigen::Index m = B.rows(), n = B.cols();
  // B⁺ is unchanged by W⁻¹ → W⁻¹/c, and B⁺(B/s) = s·B⁺(B): normalising both (in double, before
  // the conversion) keeps every Scalar entry in [−1, 1], so float neither overflows on |B| up
  // to 1e154 nor loses a tiny ω to subnormals it would not lose in double.
  scale_ = B.cwiseAbs().maxCoeff();
  double largest_weight = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (B.col(j).cwiseAbs().maxCoeff() > 0.0) largest_weight = std::max(largest_weight, inverse_weight[j]);
  }
  acting_ = scale_ > 0.0 && largest_weight > 0.0;
  if (!acting_) return;
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool acts = B.col(j).cwiseAbs().maxCoeff() > 0.0;
    const double root = acts ? std::sqrt(inverse_weight[j] / largest_weight) : 0.0;  // D_jj
    root_weight_[j] = static_cast<Scalar>(root);
    for (Eigen::Index i = 0; i < m; ++i) A_(i, j) = static_cast<Scalar>(B(i, j) / scale_ * root);  // (B/s)·D
  }
}

template <typename Scalar>
bool FactoredPseudoInverse<Scalar>::Factor(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight) {
  Reserve(B.rows(), B.cols());
  if (method_ == PseudoInverseMethod::kEigenMatrix) return FactorEigenMatrix(B, inverse_weight);
  if (method_ == PseudoInverseMethod::kPrecomputed) {
    if (cached_ && internal::SameBytes(B, cached_B_) && internal::SameBytes(inverse_weight, cached_weight_)) {
      return false;
    }
    cached_B_ = B;
    cached_weight_ = inverse_weight;
    cached_ = true;
  }
  ++factorizations_;
  rank_ = 0;
  error_growth_ = 1.0;
  dropped_axes_ = 0;
  Load(B, inverse_weight);
  const Eigen::Index m = B.rows();
  if (!acting_) {  // no actuator acts: every axis is lost
    dropped_axes_ = m >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1;
    if (method_ == PseudoInverseMethod::kPrecomputed) precomputed_.setZero();
    return true;
  }
  switch (method_) {
    case PseudoInverseMethod::kSvd: FactorSvd(); break;
    case PseudoInverseMethod::kCod: FactorCod(); break;
    case PseudoInverseMethod::kCholesky: FactorCholesky(); break;
    case PseudoInverseMethod::kPrecomputed: FactorSvd(); Precompute(); break;
    case PseudoInverseMethod::kEigen: FactorEigen(); break;
    case PseudoInverseMethod::kEigenMatrix: break;  // FactorEigenMatrix, above
  }
  return true;
}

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

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::SolveFactored(const SmallVector& r, Vector& x) const {
  const Eigen::Index m = A_.rows(), n = A_.cols();
  const Eigen::Index k = rank_;
  SmallVector y(m);
  switch (method_) {
    case PseudoInverseMethod::kSvd:
    case PseudoInverseMethod::kPrecomputed: {  // A⁺ r = Q U Σ⁺ Vᵀ r
      y.noalias() = svd_.matrixV().transpose() * r;
      y.array() *= inverse_sigma_.array();
      x.setZero(qr_.rows());
      x.head(m).noalias() = svd_.matrixU() * y;
      internal::ApplyQ(qr_, hcoeff_, x);
      return;
    }
    case PseudoInverseMethod::kCod: {  // A⁺ r = Q₁ T⁻¹ Zᵀ Πᵀ r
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
      return;
    }
    case PseudoInverseMethod::kEigen: {  // A⁺ r = Aᵀ V Λ⁺ Vᵀ r
      y.noalias() = eigen_.eigenvectors().transpose() * r;
      y.array() *= inverse_eigenvalue_.array();
      SmallVector v(m);
      v.noalias() = eigen_.eigenvectors() * y;
      for (Eigen::Index j = 0; j < n; ++j) x[j] = A_.col(j).dot(v);
      return;
    }
    case PseudoInverseMethod::kCholesky: {  // A⁺ r = Aᵀ G⁺ r, G⁺ = Πᵀ (L Lᵀ)⁺ Π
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
      return;
    }
    case PseudoInverseMethod::kEigenMatrix: return;  // not factored: Apply uses matrix()
  }
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::Precompute() {
  const Eigen::Index m = A_.rows(), n = A_.cols();
  SmallVector unit = SmallVector::Zero(m);
  for (Eigen::Index i = 0; i < m; ++i) {  // column i of D·A⁺ is D·A⁺ e_i
    unit[i] = Scalar(1);
    SolveFactored(unit, x_);
    unit[i] = Scalar(0);
    for (Eigen::Index j = 0; j < n; ++j) precomputed_(j, i) = root_weight_[j] * x_[j];
  }
}

template <typename Scalar>
template <int M>
void FactoredPseudoInverse<Scalar>::PrecomputedStep(double magnitude, const SmallVector& r, Eigen::VectorXd& step) const {
  const Eigen::Index n = precomputed_.rows();
  const Scalar* p = precomputed_.data();
  Scalar ri[M];
  for (int i = 0; i < M; ++i) ri[i] = r[i];
  for (Eigen::Index j = 0; j < n; ++j) {
    Scalar x = Scalar(0);
    for (int i = 0; i < M; ++i) x = x + p[i * n + j] * ri[i];
    step[j] = magnitude * static_cast<double>(x);
  }
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::Apply(const Eigen::VectorXd& residual, Eigen::VectorXd& step) {
  const Eigen::Index m = A_.rows(), n = A_.cols();
  step.resize(n);
  if (method_ == PseudoInverseMethod::kEigenMatrix) {
    step.setZero();
    AddMatrixStep(residual, step);
    return;
  }
  const double magnitude = residual.cwiseAbs().maxCoeff() / scale_;  // ρ = ‖r/s‖∞
  if (!acting_ || rank_ == 0 || !(magnitude > 0.0)) {  // rank 0: B⁺ = 0 (ρ may be ∞)
    step.setZero();
    return;
  }
  SmallVector r(m);  // r/(sρ), ‖·‖∞ = 1, in Scalar
  for (Eigen::Index i = 0; i < m; ++i) r[i] = static_cast<Scalar>(residual[i] / scale_ / magnitude);
  if (method_ == PseudoInverseMethod::kPrecomputed) {
    // x_j = (D·A⁺ r)_j = Σ_i P(j,i) r_i accumulated over i in order from 0 — the arithmetic of the
    // Eigen loop `x_.setZero(); x_ += precomputed_.col(i) * r[i]` it replaces — row by row with
    // the m ≤ 6 terms unrolled, instead of m passes over x.
    switch (m) {
      case 1: return PrecomputedStep<1>(magnitude, r, step);
      case 2: return PrecomputedStep<2>(magnitude, r, step);
      case 3: return PrecomputedStep<3>(magnitude, r, step);
      case 4: return PrecomputedStep<4>(magnitude, r, step);
      case 5: return PrecomputedStep<5>(magnitude, r, step);
      default: return PrecomputedStep<6>(magnitude, r, step);  // m ≤ kMaxAxes
    }
  }
  SolveFactored(r, x_);
  // B⁺ r = D·A⁺ (r/s) = ρ · D·A⁺ (r/(sρ)).
  for (Eigen::Index j = 0; j < n; ++j) step[j] = magnitude * static_cast<double>(root_weight_[j] * x_[j]);
}

template class FactoredPseudoInverse<double>;
template class FactoredPseudoInverse<float>;

}  // namespace ftalloc
