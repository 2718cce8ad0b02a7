#include "ftalloc/pseudo_inverse.h"
#include "product_kernels.h"
#include "pseudo_inverse_steps.h"

namespace ftalloc {

RedistributedPseudoInverseAllocator::RedistributedPseudoInverseAllocator(
    RedistributedPseudoInverseOptions options)
    : options_(options),
      first_pass_(options.pseudo_inverse.rank_tolerance),
      later_pass_(options.pseudo_inverse.rank_tolerance) {}

std::string_view RedistributedPseudoInverseAllocator::summary() const noexcept {
  return "fault-weighted pseudo-inverse; saturated actuators fixed at their bounds, rest re-allocated";
}

AllocatorTraits RedistributedPseudoInverseAllocator::traits() const noexcept {
  return {ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true};
}

Status RedistributedPseudoInverseAllocator::DoAllocate(const EffectiveProblem& problem,
                                                       Solution* solution) {
  const Eigen::Index n = problem.actuators();
  residual_.resize(problem.axes());
  later_pass_.Reserve(problem.axes(), n);  // sized now, so that a later first redistribution does not allocate
  pass_inverse_weight_ = problem.inverse_weight;
  Eigen::VectorXd& u = solution->u;
  const int max_passes = options_.max_passes > 0 ? options_.max_passes : static_cast<int>(n);

  // eq. 37, cached across cycles: B and W⁻¹ are those of the last call when the actuators' id is.
  if (problem.actuators_id == 0 || problem.actuators_id != first_pass_id_) {
    first_pass_.Update(problem.B, problem.inverse_weight);
    first_pass_id_ = problem.actuators_id;
  }
  const WeightedPseudoInverse* pass = &first_pass_;
  // Fixed actuators keep their bound in u; free ones restart from u_p each pass. Actuators
  // with zero inverse weight have zero rows in B⁺, so the step leaves them where they are.
  u = problem.preferred;
  int passes = 0;
  int fixed = 0;
  while (true) {
    ++passes;
    // τ − B·u_fixed − B·u_p,free, then u += B⁺·residual (Eigen's GEMV arithmetic, product_kernels.h)
    residual_ = problem.tau;
    internal::GemvAccumulate(problem.B.data(), problem.axes(), n, u.data(), -1.0, residual_.data(),
                             /*finite_matrix=*/true);
    internal::GemvAccumulate(pass->matrix().data(), n, problem.axes(), residual_.data(), 1.0, u.data());
    int newly_fixed = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (pass_inverse_weight_[j] == 0.0) continue;
      if (u[j] > problem.upper[j] || u[j] < problem.lower[j]) {
        u[j] = u[j] > problem.upper[j] ? problem.upper[j] : problem.lower[j];
        pass_inverse_weight_[j] = 0.0;  // fixed at the bound it crossed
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
    later_pass_.Update(problem.B, pass_inverse_weight_);
    pass = &later_pass_;
  }
  // Actuators that never moved (zero weight) keep u_p, which may lie outside the box.
  internal::ClampIntoBox(problem, u);
  if (fixed > 0) {  // "%d actuator(s) fixed at a bound in %d pass(es)", printf-free (status.h)
    solution->ClearMessage();
    solution->AppendInteger(fixed);
    solution->AppendText(" actuator(s) fixed at a bound in ");
    solution->AppendInteger(passes);
    solution->AppendText(" pass(es)");
  }
  solution->iterations = passes;
  return internal::PseudoInverseStatus(problem, u, options_.pseudo_inverse.demand_tolerance,
                                       first_pass_.rank(), solution);
}

}  // namespace ftalloc
