// WLS as bounded nonlinear least squares in Ceres: a reference solver, independent of the
// active-set code, in its own target (ftalloc::ceres) so that ftalloc::algorithms needs no Ceres.
#pragma once

#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"

namespace ftalloc {

struct CeresWlsOptions {
  // Ceres' stopping rules (Solver::Options): |Δcost| ≤ function_tolerance·cost,
  // max|projected gradient| ≤ gradient_tolerance, |Δu| ≤ parameter_tolerance·(|u| + tol).
  double function_tolerance = 0.0;
  double gradient_tolerance = 0.0;
  double parameter_tolerance = 0.0;
  int max_iterations = 200;
  // Actuators whose inverse weight ω/w_u is below this are held at clamp(u_p): their weight
  // (up to 1e300) would swamp Ceres' residual norms. The exact WLS optimum moves them by less
  // than 1/(weight²·γ), far below any tolerance.
  double smallest_inverse_weight = 1e-100;
  double demand_tolerance = 1e-5;  // as ActiveSetWlsOptions
};

// Residuals r = [√γ W_v (B u − τ); W_u,eff (u − u_p)] (W_u,eff = W_u with eq. 32's fault weights),
// parameter bounds u̲ ≤ u ≤ ū, Ceres' trust-region solver with a dense QR. Allocates on every
// call (Ceres builds its problem), so it declares allocation_free = false.
class CeresWlsAllocator final : public Allocator {
 public:
  explicit CeresWlsAllocator(CeresWlsOptions options = {}) : options_(options) {}
  std::string_view name() const noexcept override { return "ceres-wls"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  CeresWlsOptions options_;
};

// Adds the allocators of ftalloc::ceres to `registry`.
void RegisterCeresAllocators(Registry& registry);

}  // namespace ftalloc
