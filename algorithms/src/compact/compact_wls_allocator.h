// "compact-wls", "compact-wls-f32": Härkegård's WLS (the problem of active-set-wls) by
// BasicCompactWlsSolver, the active set written for small code (docs/compact-wls.md).
#pragma once

#include <type_traits>

#include "cold.h"
#include "compact_wls_solver.h"
#include "float_boundary.h"
#include "ftalloc/allocator.h"
#include "ftalloc/allocators.h"
#include "wls_weights.h"

namespace ftalloc {

// Every call from clamp(u_p). Float: through FloatBoundary, τ_achieved and the status in double,
// as the other "-f32" active sets (docs/float32.md).
template <typename Scalar>
class BasicCompactWlsAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit BasicCompactWlsAllocator(CompactWlsOptions options = CompactWlsOptionsFor<Scalar>());
  FTALLOC_COLD ~BasicCompactWlsAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override {}

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  using Solver = BasicCompactWlsSolver<Scalar>;
  // The answer of a solve: u, the multipliers and the status from the solver's.
  Status Finish(const EffectiveProblem& problem, Status solved, const AxisVector& lambda, const Eigen::VectorXd& g,
                Solution* solution);

  CompactWlsOptions options_;
  Solver solver_;
  WlsWeights weights_{std::is_same_v<Scalar, double>};  // d = ω/w_u², c = 1/(γ w_v²)
  typename ScalarTypes<Scalar>::Vector u_;             // the solver's answer
  // Scalar = double only: τ with the axes whose γ(w_v τ)² overflows clamped.
  Eigen::VectorXd representable_tau_;
  // Scalar = float only: the normalised problem and the multipliers in double.
  FloatBoundary boundary_;
  AxisVector demand_multiplier_;
  Eigen::VectorXd bound_multiplier_;
};

template <> Status BasicCompactWlsAllocator<double>::DoAllocate(const EffectiveProblem&, Solution*);
template <> Status BasicCompactWlsAllocator<float>::DoAllocate(const EffectiveProblem&, Solution*);
extern template class BasicCompactWlsAllocator<double>;
extern template class BasicCompactWlsAllocator<float>;

}  // namespace ftalloc
