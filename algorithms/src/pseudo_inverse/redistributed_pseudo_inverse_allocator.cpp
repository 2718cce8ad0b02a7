// "redistributed-pseudo-inverse" and its float32 twin "redistributed-pseudo-inverse-f32".
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "demand_met.h"
#include "pseudo_inverse.h"
#include "apply_pseudo_inverse.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {
namespace {

// The B⁺ of the passes after the first, over the actuators still free. Double: the eigen-
// decomposition (floor √(64 ε_d) = 1.2e-7, below the family's 1e-5). Float: fixing actuators
// leaves B_F W_F^{-½} ill conditioned (σ_min/σ_max 2.8e-4 on a random 5×8), below the Gram floor
// 2.8e-3, so kCod (floor 64 ε_f = 7.6e-6 < 1e-5, error ~κ ε_f, not κ² ε_f) keeps what double keeps.
template <typename Scalar>
constexpr PseudoInverseMethod kLaterPassMethod =
    std::is_same_v<Scalar, float> ? PseudoInverseMethod::kCod : PseudoInverseMethod::kEigenMatrix;

}  // namespace

template <typename Scalar>
BasicRedistributedPseudoInverseAllocator<Scalar>::BasicRedistributedPseudoInverseAllocator(
    RedistributedPseudoInverseOptions options)
    : options_(options),
      first_pass_(kMethod<kFaultWeightedMethod<Scalar>>, options.pseudo_inverse.rank_tolerance),
      later_pass_(kMethod<kLaterPassMethod<Scalar>>, options.pseudo_inverse.rank_tolerance) {}

template <typename Scalar>
std::string_view BasicRedistributedPseudoInverseAllocator<Scalar>::name() const noexcept {
  return std::is_same_v<Scalar, float> ? "redistributed-pseudo-inverse-f32" : "redistributed-pseudo-inverse";
}

template <typename Scalar>
std::string_view BasicRedistributedPseudoInverseAllocator<Scalar>::summary() const noexcept {
  return std::is_same_v<Scalar, float>
             ? "float32 fault-weighted pseudo-inverse; saturated actuators fixed at their bounds, rest re-allocated"
             : "fault-weighted pseudo-inverse; saturated actuators fixed at their bounds, rest re-allocated";
}

template <typename Scalar>
AllocatorTraits BasicRedistributedPseudoInverseAllocator<Scalar>::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         DemandTolerance<Scalar>(options_.pseudo_inverse.demand_tolerance)};
  traits.epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  return traits;  // condition_power 2: the first pass's B⁺ from the eigen-decomposition of B W⁻¹ Bᵀ
}

template <typename Scalar>
Status BasicRedistributedPseudoInverseAllocator<Scalar>::DoAllocate(const EffectiveProblem& problem,
                                                                     Solution* solution) {
  const Eigen::Index n = problem.actuators();
  residual_.resize(problem.axes());
  later_pass_.Reserve(problem.axes(), n);  // sized now, so that a later first redistribution does not allocate
  pass_inverse_weight_ = problem.inverse_weight;
  Eigen::VectorXd& u = solution->u;
  const int max_passes = options_.max_passes > 0 ? options_.max_passes : static_cast<int>(n);
  const double epsilon = static_cast<double>(std::numeric_limits<Scalar>::epsilon());

  // eq. 37, cached across cycles: B and W⁻¹ are those of the last call when the actuators' id is.
  if (problem.actuators_id == 0 || problem.actuators_id != first_pass_id_) {
    first_pass_id_ = 0;  // until the update has succeeded
    first_pass_.Reserve(problem.axes(), n);
    first_pass_.Factor(problem.B, problem.inverse_weight);
    first_pass_id_ = problem.actuators_id;
  }
  FactoredPseudoInverse<Scalar>* pass = &first_pass_;
  // Fixed actuators keep their bound in u; free ones restart from u_p each pass. Actuators
  // with zero inverse weight have zero rows in B⁺, so the step leaves them where they are.
  u = problem.preferred;
  int passes = 0;
  int fixed = 0;
  while (true) {
    ++passes;
    // τ − B·u_fixed − B·u_p,free, then u += B⁺·residual
    internal::DemandResidual(problem, u, residual_);
    internal::AddPseudoInverseStep(*pass, u, residual_, u);
    // An actuator that reaches its bound to within the step's rounding (ShorteningRounding of
    // the pass's B⁺, of its range, |u_p| and the largest step, as ShortenIntoBox) is fixed
    // there: a boundary demand puts some exactly on a bound, and which side rounding lands them
    // on changed with the actuators' order — fixed in one, free in the other, a different
    // redistribution (float, the paper AUV with a stuck rudder: τ_achieved 0.62 apart).
    const double rounding = internal::ShorteningRounding(epsilon, pass->error_growth());
    double largest_step = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (pass_inverse_weight_[j] != 0.0) largest_step = std::max(largest_step, std::abs(u[j] - problem.preferred[j]));
    }
    int newly_fixed = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (pass_inverse_weight_[j] == 0.0) continue;
      const double slack =
          internal::RoundingSlack(rounding, problem.lower[j], problem.upper[j], problem.preferred[j], largest_step);
      const bool at_upper = u[j] >= problem.upper[j] - slack, at_lower = u[j] <= problem.lower[j] + slack;
      if (at_upper || at_lower) {
        // Both (a range within the slack): the bound it crossed, else the nearer.
        const bool upper = at_upper && (!at_lower || u[j] - problem.upper[j] >= problem.lower[j] - u[j]);
        u[j] = upper ? problem.upper[j] : problem.lower[j];
        pass_inverse_weight_[j] = 0.0;  // fixed at the bound it reached
        ++newly_fixed;
      }
    }
    fixed += newly_fixed;
    if (newly_fixed == 0 || passes >= max_passes || (pass_inverse_weight_.array() == 0.0).all()) {
      break;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (pass_inverse_weight_[j] != 0.0) u[j] = problem.preferred[j];
    }
    later_pass_.Factor(problem.B, pass_inverse_weight_);
    pass = &later_pass_;
  }
  // Actuators that never moved (zero weight) keep u_p, which may lie outside the box.
  internal::ClampIntoBox(problem, u);
  solution->diagnostics.fixed_at_bound = fixed;
  solution->iterations = passes;
  return internal::PseudoInverseStatus(problem, u, DemandTolerance<Scalar>(options_.pseudo_inverse.demand_tolerance),
                                       first_pass_.rank(), solution);
}

template <typename Scalar>
BasicRedistributedPseudoInverseAllocator<Scalar>::~BasicRedistributedPseudoInverseAllocator() = default;

template class BasicRedistributedPseudoInverseAllocator<double>;
template class BasicRedistributedPseudoInverseAllocator<float>;

}  // namespace ftalloc
