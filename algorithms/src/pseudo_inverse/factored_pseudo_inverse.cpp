#include "factored_pseudo_inverse.h"

#include <algorithm>
#include <cmath>

#include "small_kernels.h"

namespace ftalloc {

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
template <PseudoInverseMethod M>
auto FactoredPseudoInverse<Scalar>::OperationsOf() noexcept -> const Operations& {
  using Self = FactoredPseudoInverse;
  using Method = PseudoInverseMethod;
  if constexpr (M == Method::kEigenMatrix) {
    static constexpr Operations kOperations{&Self::FactorEigenMatrix, nullptr, &Self::SolveNothing};
    return kOperations;
  } else {
    static constexpr Operations kOperations{
        &Self::FactorByDecomposition,
        M == Method::kSvd           ? &Self::FactorSvd
        : M == Method::kCod         ? &Self::FactorCod
        : M == Method::kCholesky    ? &Self::FactorCholesky
        : M == Method::kPrecomputed ? &Self::FactorSvdThenPrecompute
                                    : &Self::FactorEigen,
        M == Method::kSvd || M == Method::kPrecomputed ? &Self::SolveSvd
        : M == Method::kCod                            ? &Self::SolveCod
        : M == Method::kCholesky                       ? &Self::SolveCholesky
                                                       : &Self::SolveEigen};
    return kOperations;
  }
}

template <typename Scalar>
auto FactoredPseudoInverse<Scalar>::OperationsOf(PseudoInverseMethod method) noexcept -> const Operations& {
  switch (method) {
    case PseudoInverseMethod::kSvd: return OperationsOf<PseudoInverseMethod::kSvd>();
    case PseudoInverseMethod::kCod: return OperationsOf<PseudoInverseMethod::kCod>();
    case PseudoInverseMethod::kCholesky: return OperationsOf<PseudoInverseMethod::kCholesky>();
    case PseudoInverseMethod::kPrecomputed: return OperationsOf<PseudoInverseMethod::kPrecomputed>();
    case PseudoInverseMethod::kEigen: return OperationsOf<PseudoInverseMethod::kEigen>();
    case PseudoInverseMethod::kEigenMatrix: break;
  }
  return OperationsOf<PseudoInverseMethod::kEigenMatrix>();
}

template <typename Scalar>
FactoredPseudoInverse<Scalar>::FactoredPseudoInverse(PseudoInverseMethod method, double rank_tolerance)
    : FactoredPseudoInverse(method, rank_tolerance, OperationsOf(method)) {}

template <typename Scalar>
FactoredPseudoInverse<Scalar>::FactoredPseudoInverse(PseudoInverseMethod method, double rank_tolerance,
                                                     const Operations& operations)
    : method_(method),
      operations_(&operations),
      rank_tolerance_(rank_tolerance),
      threshold_(RankThreshold(method, std::sqrt(rank_tolerance), Eigen::NumTraits<Scalar>::epsilon())) {}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::Resize(Eigen::Index m, Eigen::Index n) {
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
  return (this->*operations_->factor)(B, inverse_weight);
}

template <typename Scalar>
bool FactoredPseudoInverse<Scalar>::FactorByDecomposition(const Eigen::MatrixXd& B,
                                                          const Eigen::VectorXd& inverse_weight) {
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
  (this->*operations_->decompose)();
  return true;
}

template <typename Scalar>
void FactoredPseudoInverse<Scalar>::FactorSvdThenPrecompute() {
  FactorSvd();
  Precompute();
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
#define FTALLOC_OPERATIONS_OF(method)                                                                     \
  template auto FactoredPseudoInverse<double>::OperationsOf<PseudoInverseMethod::method>() noexcept      \
      -> const Operations&;                                                                             \
  template auto FactoredPseudoInverse<float>::OperationsOf<PseudoInverseMethod::method>() noexcept       \
      -> const Operations&;
FTALLOC_OPERATIONS_OF(kSvd)
FTALLOC_OPERATIONS_OF(kCod)
FTALLOC_OPERATIONS_OF(kCholesky)
FTALLOC_OPERATIONS_OF(kPrecomputed)
FTALLOC_OPERATIONS_OF(kEigen)
FTALLOC_OPERATIONS_OF(kEigenMatrix)
#undef FTALLOC_OPERATIONS_OF

}  // namespace ftalloc
