#include "ftalloc/factored_pseudo_inverse_allocator.h"

#include <algorithm>
#include <limits>

#include <cmath>
#include <type_traits>

#include "product_kernels.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {
namespace {

constexpr int kMethods = 5;  // in PseudoInverseMethod's order
constexpr const char* kNames[2][kMethods] = {
    {"svd-pseudo-inverse", "cod-pseudo-inverse", "cholesky-pseudo-inverse", "precomputed-pseudo-inverse",
     "eigen-pseudo-inverse"},
    {"svd-pseudo-inverse-f32", "cod-pseudo-inverse-f32", "cholesky-pseudo-inverse-f32",
     "precomputed-pseudo-inverse-f32", "eigen-pseudo-inverse-f32"}};
constexpr const char* kSummaries[2][kMethods] = {
    {"fault-weighted pseudo-inverse (eq. 37) by QR + SVD of R; step shortened into the box",
     "fault-weighted pseudo-inverse (eq. 37) by complete orthogonal decomposition (pivoted QR); shortened",
     "fault-weighted pseudo-inverse (eq. 37) by pivoted Cholesky of B W^-1 B^T; shortened",
     "fault-weighted pseudo-inverse (eq. 37) precomputed by SVD while B is constant; shortened",
     "fault-weighted pseudo-inverse (eq. 37) by eigen-decomposition of B W^-1 B^T every call; shortened"},
    {"float32 fault-weighted pseudo-inverse (eq. 37) by QR + SVD of R; step shortened into the box",
     "float32 fault-weighted pseudo-inverse (eq. 37) by complete orthogonal decomposition; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) by pivoted Cholesky of B W^-1 B^T; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) precomputed by SVD while B is constant; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) by eigen-decomposition of B W^-1 B^T; shortened"}};

// W = I (PseudoInverseWeights::kUnit): the plain pseudo-inverse, in double then float.
constexpr const char* kUnitNames[2] = {"pseudo-inverse", "pseudo-inverse-f32"};
constexpr const char* kUnitSummaries[2] = {
    "plain Moore-Penrose pseudo-inverse, no fault weights, factored; step shortened into the box",
    "float32 plain Moore-Penrose pseudo-inverse, no fault weights; step shortened into the box"};

template <typename Scalar>
constexpr int kScalarIndex = std::is_same_v<Scalar, float> ? 1 : 0;

}  // namespace

template <typename Scalar>
FactoredPseudoInverseAllocator<Scalar>::FactoredPseudoInverseAllocator(PseudoInverseMethod method,
                                                                      PseudoInverseWeights weights,
                                                                      PseudoInverseOptions options)
    : method_(method),
      weights_(weights),
      options_(options),
      pseudo_inverse_(method, std::sqrt(options.rank_tolerance)) {}

template <typename Scalar>
std::string_view FactoredPseudoInverseAllocator<Scalar>::name() const noexcept {
  if (weights_ == PseudoInverseWeights::kUnit) return kUnitNames[kScalarIndex<Scalar>];
  return kNames[kScalarIndex<Scalar>][static_cast<int>(method_)];
}

template <typename Scalar>
std::string_view FactoredPseudoInverseAllocator<Scalar>::summary() const noexcept {
  if (weights_ == PseudoInverseWeights::kUnit) return kUnitSummaries[kScalarIndex<Scalar>];
  return kSummaries[kScalarIndex<Scalar>][static_cast<int>(method_)];
}

template <typename Scalar>
const Eigen::VectorXd& FactoredPseudoInverseAllocator<Scalar>::InverseWeight(const EffectiveProblem& problem) {
  if (weights_ == PseudoInverseWeights::kFault) return problem.inverse_weight;
  unit_inverse_weight_.resize(problem.actuators());
  for (Eigen::Index j = 0; j < problem.actuators(); ++j) {
    unit_inverse_weight_[j] = problem.free[j] ? 1.0 : 0.0;  // W = I over the free actuators
  }
  return unit_inverse_weight_;
}

template <typename Scalar>
AllocatorTraits FactoredPseudoInverseAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         DemandTolerance<Scalar>(options_.demand_tolerance)};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const bool normal_equations = method_ == PseudoInverseMethod::kCholesky || method_ == PseudoInverseMethod::kEigen;
  traits.condition_power = normal_equations ? 2 : 1;
  return traits;
}

template <typename Scalar>
Status FactoredPseudoInverseAllocator<Scalar>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  residual_.resize(problem.axes());
  step_.resize(problem.actuators());
  // eq. 37. kPrecomputed keeps B⁺ while B and W⁻¹ stay; with the same actuators' id they have.
  const bool cached = method_ == PseudoInverseMethod::kPrecomputed && problem.actuators_id != 0 &&
                      problem.actuators_id == factored_id_;
  if (!cached) {
    factored_id_ = 0;  // until Factor() has succeeded
    pseudo_inverse_.Factor(problem.B, InverseWeight(problem));
    factored_id_ = problem.actuators_id;
  }
  residual_ = problem.tau;  // τ − B u_p, in double, with Eigen's GEMV arithmetic (product_kernels.h)
  internal::GemvAccumulate(problem.B.data(), problem.axes(), problem.actuators(), problem.preferred.data(), -1.0,
                           residual_.data(), /*finite_matrix=*/true);  // B validated finite
  pseudo_inverse_.Apply(residual_, step_);  // B⁺(τ − B u_p), in Scalar
  for (Eigen::Index j = 0; j < problem.actuators(); ++j) solution->u[j] = problem.preferred[j] + step_[j];
  // B⁺τ is accurate to about ε·error_growth() of Scalar (κ or κ² of the kept part).
  const double epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const double alpha = internal::ShortenIntoBox(
      problem, solution->u, internal::ShorteningRounding(epsilon, pseudo_inverse_.error_growth()));
  if (alpha < 1.0) internal::SetShortenedMessage(alpha, solution);
  solution->iterations = 1;
  const int rank = pseudo_inverse_.rank();
  const Status status =
      internal::PseudoInverseStatus(problem, solution->u, traits().demand_tolerance, rank, solution);
  if (rank < problem.axes()) {
    solution->diagnostics.dropped_axes = pseudo_inverse_.dropped_axes();
    // "; %s dropped axes (sigma <= %.2g sigma_max):" and " %d" per axis, printf-free (status.h)
    solution->AppendText("; ");
    solution->AppendText(ToString(method_));
    solution->AppendText(" dropped axes (sigma <= ");
    solution->AppendGeneral(pseudo_inverse_.threshold(), 2);
    solution->AppendText(" sigma_max):");
    for (int i = 0; i < problem.axes(); ++i) {
      if ((pseudo_inverse_.dropped_axes() >> i) & 1u) {
        solution->AppendText(" ");
        solution->AppendInteger(i);
      }
    }
  }
  return status;
}

template class FactoredPseudoInverseAllocator<double>;
template class FactoredPseudoInverseAllocator<float>;

}  // namespace ftalloc
