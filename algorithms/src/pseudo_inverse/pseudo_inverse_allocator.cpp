// BasicPseudoInverseAllocator: eq. 37 by any factorization, with unit or fault weights, cached
// or factored every call, then shortened into the box.
#include <limits>
#include <type_traits>

#include "apply_pseudo_inverse.h"
#include "demand_met.h"
#include "pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {
namespace {

constexpr int kMethods = 6;  // in PseudoInverseMethod's order
constexpr const char* kNames[2][kMethods] = {
    {"svd-pseudo-inverse", "cod-pseudo-inverse", "cholesky-pseudo-inverse", "precomputed-pseudo-inverse",
     "eigen-pseudo-inverse", "weighted-pseudo-inverse"},
    {"svd-pseudo-inverse-f32", "cod-pseudo-inverse-f32", "cholesky-pseudo-inverse-f32",
     "precomputed-pseudo-inverse-f32", "eigen-pseudo-inverse-f32", "weighted-pseudo-inverse-f32"}};
constexpr const char* kSummaries[2][kMethods] = {
    {"fault-weighted pseudo-inverse (eq. 37) by QR + SVD of R; step shortened into the box",
     "fault-weighted pseudo-inverse (eq. 37) by complete orthogonal decomposition (pivoted QR); shortened",
     "fault-weighted pseudo-inverse (eq. 37) by pivoted Cholesky of B W^-1 B^T; shortened",
     "fault-weighted pseudo-inverse (eq. 37) precomputed by SVD while B is constant; shortened",
     "fault-weighted pseudo-inverse (eq. 37) by eigen-decomposition of B W^-1 B^T every call; shortened",
     "fault-weighted pseudo-inverse (eq. 37); step shortened into the box"},
    {"float32 fault-weighted pseudo-inverse (eq. 37) by QR + SVD of R; step shortened into the box",
     "float32 fault-weighted pseudo-inverse (eq. 37) by complete orthogonal decomposition; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) by pivoted Cholesky of B W^-1 B^T; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) precomputed by SVD while B is constant; shortened",
     "float32 fault-weighted pseudo-inverse (eq. 37) by eigen-decomposition of B W^-1 B^T; shortened",
     "fault-weighted pseudo-inverse (eq. 37) formed in double; step shortened into the box"}};

// W = I (PseudoInverseWeights::kUnit): the plain pseudo-inverse, in double then float.
constexpr const char* kUnitNames[2] = {"pseudo-inverse", "pseudo-inverse-f32"};
constexpr const char* kUnitSummaries[2] = {
    "plain Moore-Penrose pseudo-inverse, no fault weights; step shortened into the box",
    "float32 plain Moore-Penrose pseudo-inverse, no fault weights; step shortened into the box"};

template <typename Scalar>
constexpr int kScalarIndex = std::is_same_v<Scalar, float> ? 1 : 0;

}  // namespace

template <typename Scalar>
BasicPseudoInverseAllocator<Scalar>::BasicPseudoInverseAllocator(PseudoInverseMethod method,
                                                                PseudoInverseWeights weights,
                                                                PseudoInverseCaching caching,
                                                                PseudoInverseOptions options)
    : weights_(weights), caching_(caching), options_(options), pseudo_inverse_(method, options.rank_tolerance) {}

template <typename Scalar>
std::string_view BasicPseudoInverseAllocator<Scalar>::name() const noexcept {
  if (weights_ == PseudoInverseWeights::kUnit) return kUnitNames[kScalarIndex<Scalar>];
  return kNames[kScalarIndex<Scalar>][static_cast<int>(pseudo_inverse_.method())];
}

template <typename Scalar>
std::string_view BasicPseudoInverseAllocator<Scalar>::summary() const noexcept {
  if (weights_ == PseudoInverseWeights::kUnit) return kUnitSummaries[kScalarIndex<Scalar>];
  return kSummaries[kScalarIndex<Scalar>][static_cast<int>(pseudo_inverse_.method())];
}

template <typename Scalar>
AllocatorTraits BasicPseudoInverseAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         DemandTolerance<Scalar>(options_.demand_tolerance)};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const PseudoInverseMethod method = pseudo_inverse_.method();
  const bool orthogonal = method == PseudoInverseMethod::kSvd || method == PseudoInverseMethod::kCod ||
                          method == PseudoInverseMethod::kPrecomputed;
  traits.condition_power = orthogonal ? 1 : 2;  // 2: the normal equations B W⁻¹ Bᵀ
  return traits;
}

template <typename Scalar>
const Eigen::VectorXd& BasicPseudoInverseAllocator<Scalar>::InverseWeight(const EffectiveProblem& problem) {
  if (weights_ == PseudoInverseWeights::kFault) return problem.inverse_weight;
  unit_inverse_weight_.resize(problem.actuators());
  for (Eigen::Index j = 0; j < problem.actuators(); ++j) {
    unit_inverse_weight_[j] = problem.free[j] ? 1.0 : 0.0;  // W = I over the free actuators
  }
  return unit_inverse_weight_;
}

template <typename Scalar>
Status BasicPseudoInverseAllocator<Scalar>::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  residual_.resize(problem.axes());
  // eq. 37. B and W⁻¹ are those of the last call when the actuators' id is.
  const bool cached = caching_ == PseudoInverseCaching::kWhileSameActuators && problem.actuators_id != 0 &&
                      problem.actuators_id == factored_id_;
  if (!cached) {
    factored_id_ = 0;  // until Factor() has succeeded
    pseudo_inverse_.Factor(problem.B, InverseWeight(problem));
    factored_id_ = problem.actuators_id;
  }
  internal::DemandResidual(problem, problem.preferred, residual_);  // τ − B u_p, in double
  internal::AddPseudoInverseStep(pseudo_inverse_, problem.preferred, residual_, solution->u);  // B⁺ in Scalar
  // B⁺τ is accurate to about ε·error_growth() of Scalar (κ or κ² of the kept part).
  const double epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const double alpha = internal::ShortenIntoBox(
      problem, solution->u, internal::ShorteningRounding(epsilon, pseudo_inverse_.error_growth()));
  solution->diagnostics.step_fraction = alpha;
  solution->iterations = 1;
  const Status status = internal::PseudoInverseStatus(
      problem, solution->u, DemandTolerance<Scalar>(options_.demand_tolerance), pseudo_inverse_.rank(), solution);
  // Nonzero exactly when a factored method lost rank (kEigenMatrix does not name axes).
  solution->diagnostics.dropped_axes = pseudo_inverse_.dropped_axes();
  solution->diagnostics.drop_threshold = pseudo_inverse_.threshold();
  return status;
}

template <typename Scalar>
BasicPseudoInverseAllocator<Scalar>::~BasicPseudoInverseAllocator() = default;

template class BasicPseudoInverseAllocator<double>;
template class BasicPseudoInverseAllocator<float>;

}  // namespace ftalloc
