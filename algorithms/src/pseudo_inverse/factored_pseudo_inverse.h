// The one pseudo-inverse core: the weighted pseudo-inverse step B⁺r of eq. 37,
// B⁺ = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹, by one of several factorizations, in a chosen scalar type (double or
// float), with rank loss handled at a stated threshold. Allocation-free after Reserve() / the
// first Factor() of a size.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "cold.h"
#include "ftalloc/allocators.h"
#include "ftalloc/problem.h"

namespace ftalloc {

// The rank threshold δ on singular values of A relative to the largest, for `method` in a
// scalar with machine epsilon `epsilon`: max(requested, floor) with floor = 64ε for the
// orthogonal methods (what an n ≤ 32 Householder QR resolves) and sqrt(64ε) for kCholesky and
// kEigen (G holds σ², so they resolve only σ ≥ sqrt(ε)σ_max); kEigenMatrix: as requested. In
// double the family's 1e-5 (eigenvalues of BW⁻¹Bᵀ at 1e-10) is above both floors; in float the
// Gram floor 2.8e-3 wins.
double RankThreshold(PseudoInverseMethod method, double requested, double epsilon) noexcept;

// The method as a type, for the constructor that links that method's code alone.
template <PseudoInverseMethod M>
inline constexpr std::integral_constant<PseudoInverseMethod, M> kMethod{};

template <typename Scalar>
class FactoredPseudoInverse {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using SmallMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxAxes, kMaxAxes>;
  using SmallVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1>;

  // rank_tolerance: on the eigenvalues of B W⁻¹ Bᵀ (PseudoInverseOptions::rank_tolerance); its
  // square root is the requested δ on singular values, raised to the method's floor.
  // Any method, chosen at run time: a program constructing one links all six.
  FTALLOC_COLD FactoredPseudoInverse(PseudoInverseMethod method, double rank_tolerance);
  // The method M, fixed where it is built: a program links M's factorization only (a Cortex-M
  // image of the clipped pseudo-inverse carries no SVD).
  template <PseudoInverseMethod M>
  FTALLOC_COLD FactoredPseudoInverse(std::integral_constant<PseudoInverseMethod, M>, double rank_tolerance)
      : FactoredPseudoInverse(M, rank_tolerance, OperationsOf<M>()) {}

  // Sizes every buffer for m×n, so that the first Factor() of that size allocates nothing.
  void Reserve(Eigen::Index axes, Eigen::Index actuators) {
    if (A_.rows() != axes || A_.cols() != actuators) Resize(axes, actuators);
  }
  // Factors B W⁻¹ (inverse weights ≥ 0; 0 removes an actuator); returns whether it did.
  // kPrecomputed and kEigenMatrix do the work only when B or inverse_weight changed since the
  // last call; the others factor on every call.
  bool Factor(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight);
  // step = B⁺ residual (residual: m, units of τ; step: n, command units), computed in Scalar on
  // the residual scaled to ‖·‖∞ = 1, converted back to double (kEigenMatrix: in double).
  void Apply(const Eigen::VectorXd& residual, Eigen::VectorXd& step);
  // u = start + B⁺ residual (u may be start): kEigenMatrix accumulates matrix()·residual into
  // u = start, the others add Apply's step. internal::AddPseudoInverseStep inlines the former.
  void Step(const Eigen::VectorXd& start, const Eigen::VectorXd& residual, Eigen::VectorXd& u) {
    if (&u != &start) u.resize(start.size());
    if (method_ == PseudoInverseMethod::kEigenMatrix) {
      if (&u != &start) u = start;
      return AddMatrixStep(residual, u);
    }
    Apply(residual, step_);
    for (Eigen::Index j = 0; j < u.size(); ++j) u[j] = start[j] + step_[j];
  }

  PseudoInverseMethod method() const { return method_; }
  const Eigen::MatrixXd& matrix() const { return matrix_.pseudo_inverse; }  // kEigenMatrix: B⁺, n×m
  int rank() const { return rank_; }
  // Bit i: axis i was dropped (kCod, kCholesky: the pivoted-out axes; kSvd, kPrecomputed, kEigen:
  // the axis with the largest component of each dropped left singular vector / eigenvector;
  // kEigenMatrix: 0, it does not name them).
  std::uint64_t dropped_axes() const { return dropped_axes_; }
  double threshold() const { return threshold_; }  // δ in use
  // How much the factorization magnifies rounding in the step, from its own numbers: κ of the
  // kept part of A for the orthogonal methods (σ_max/σ_min kept; COD: |R₁₁| diagonal ratio), κ²
  // for the normal equations (kCholesky: squared pivot ratio of L, kEigen: λ_max/λ_min kept).
  // B⁺r is accurate to about ε·error_growth() relative; 1 when nothing acts.
  double error_growth() const { return error_growth_; }
  long factorizations() const { return factorizations_; }

 private:
  // A method's steps: Factor() (kEigenMatrix: its own; the others: FactorByDecomposition), the
  // decomposition of A and the solve A⁺r with it. Reached through these pointers only, so
  // that a method no constructor names is not linked.
  struct Operations {
    bool (FactoredPseudoInverse::*factor)(const Eigen::MatrixXd&, const Eigen::VectorXd&);
    void (FactoredPseudoInverse::*decompose)();
    void (FactoredPseudoInverse::*solve)(const SmallVector&, Vector&) const;
  };
  template <PseudoInverseMethod M>
  static const Operations& OperationsOf() noexcept;
  static const Operations& OperationsOf(PseudoInverseMethod method) noexcept;
  FTALLOC_COLD FactoredPseudoInverse(PseudoInverseMethod method, double rank_tolerance, const Operations& operations);
  FTALLOC_COLD void Resize(Eigen::Index axes, Eigen::Index actuators);  // Reserve(), when m or n changed

  bool FactorByDecomposition(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight);
  void Load(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight);
  void LoadTransposeForQr();  // qr_ ← [Aᵀ; 0] (max(n, m)×m)
  void FactorSvd();
  void FactorSvdThenPrecompute();
  void FactorCod();
  void FactorCholesky();
  void FactorEigen();
  bool FactorEigenMatrix(const Eigen::MatrixXd& B, const Eigen::VectorXd& inverse_weight);
  void FormEigenMatrix();
  void AddMatrixStep(const Eigen::VectorXd& residual, Eigen::VectorXd& u) const;  // u += matrix()·residual
  void Precompute();
  // Whether B⁺ can hold a direction of A of singular value σ: its entries there are up to
  // 1/(σ s) each and kMaxAxes such add (as kEigenMatrix's rule). B all subnormal: not.
  bool Representable(double sigma) const { return std::isfinite(kMaxAxes / (sigma * scale_)); }
  // kPrecomputed's Apply for m = M: step = magnitude · D·A⁺ r.
  template <int M>
  void PrecomputedStep(double magnitude, const SmallVector& r, Eigen::VectorXd& step) const;
  // x (n) ← A⁺ r for the current factorization (not kPrecomputed's matrix).
  void SolveFactored(const SmallVector& r, Vector& x) const { (this->*operations_->solve)(r, x); }
  void SolveSvd(const SmallVector& r, Vector& x) const;  // kSvd, kPrecomputed: Q U Σ⁺ Vᵀ r
  void SolveCod(const SmallVector& r, Vector& x) const;
  void SolveEigen(const SmallVector& r, Vector& x) const;
  void SolveCholesky(const SmallVector& r, Vector& x) const;
  void SolveNothing(const SmallVector&, Vector&) const {}  // kEigenMatrix: Apply uses matrix()

  // kEigenMatrix's buffers, in double whatever Scalar (the B⁺ of G = B W⁻¹ Bᵀ, normalised).
  struct EigenMatrix {
    Eigen::MatrixXd scaled_B;          // m×n, B / max|B|
    Eigen::VectorXd normalized_weight;  // n, W⁻¹ / max W⁻¹
    Eigen::MatrixXd weighted_B;        // m×n, B W⁻¹ (normalised)
    AxisMatrix gram;                   // m×m, G = B W⁻¹ Bᵀ
    Eigen::SelfAdjointEigenSolver<AxisMatrix> eigen;
    AxisVector inverse_eigenvalue;     // m, Λ⁺
    AxisMatrix scaled_vectors;         // m×m, V Λ⁺
    AxisMatrix gram_inverse;           // m×m, G⁺
    Eigen::MatrixXd pseudo_inverse;    // n×m, B⁺
  };

  PseudoInverseMethod method_;
  const Operations* operations_;
  double rank_tolerance_;         // on eigenvalues of G (kEigenMatrix's threshold)
  double threshold_;
  double scale_ = 1.0;            // s = max|B_ij|
  bool acting_ = false;           // some actuator acts (else B⁺ = 0)
  Matrix A_;                      // m×n, (B/s)·D
  Vector root_weight_;            // n, diag(D)
  Matrix qr_;                     // max(n, m)×m, Householder QR of [Aᵀ; 0] (R above, reflectors below)
  SmallVector hcoeff_;            // m, reflector coefficients of qr_
  std::array<int, kMaxAxes> permutation_{};  // kCod, kCholesky: axis at each pivot position
  Eigen::JacobiSVD<SmallMatrix, Eigen::NoQRPreconditioner> svd_;  // kSvd: of R
  SmallVector inverse_sigma_;     // kSvd: Σ⁺
  SmallMatrix small_;             // kCod: [R11 R12]ᵀ then its QR; kCholesky: L of G
  SmallVector small_hcoeff_;      // kCod: reflector coefficients of small_
  SmallMatrix factor_gram_;       // kCholesky after rank loss: Cholesky of LᵀL (k×k)
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eigen_;  // kEigen: of G
  SmallVector inverse_eigenvalue_;  // kEigen: Λ⁺
  Matrix precomputed_;            // kPrecomputed: n×m, D·A⁺
  EigenMatrix matrix_;            // kEigenMatrix
  Eigen::MatrixXd cached_B_;      // kPrecomputed, kEigenMatrix: the B and W⁻¹ of the cached B⁺
  Eigen::VectorXd cached_weight_;
  bool cached_ = false;
  Vector x_;                      // max(n, m), scratch
  Eigen::VectorXd step_;          // n, Step's B⁺ residual
  int rank_ = 0;
  double error_growth_ = 1.0;
  std::uint64_t dropped_axes_ = 0;
  long factorizations_ = 0;
};

extern template class FactoredPseudoInverse<double>;
extern template class FactoredPseudoInverse<float>;

}  // namespace ftalloc
