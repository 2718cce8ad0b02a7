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
  // Actuators whose inverse weight W⁻¹ = ω/w_u² is below this are held at clamp(u_p): their
  // residual weight √W (up to 1e154) would swamp Ceres' residual norms. The exact WLS optimum
  // moves them by less than W⁻¹·|Bᵀλ|, far below any tolerance.
  double smallest_inverse_weight = 1e-100;
  double demand_tolerance = 1e-5;  // as ActiveSetWlsOptions
  // The polish after Ceres (ceres_wls_allocator.cpp): Ceres' projected trust region stalls short
  // of the optimum when many bounds are active, so its answer's bounds seed a primal active-set
  // method on the same least squares in plain Eigen (QR of the free columns of J).
  bool polish = true;
  // A command within snap_tolerance·(ū − u̲) of a bound starts the polish held at that bound.
  double snap_tolerance = 1e-9;
  // A held bound is released when its gradient points into the box by more than
  // sign_tolerance·H_jj·(ū_j − u̲_j) (H_jj the curvature along u_j): scale-aware KKT signs.
  double sign_tolerance = 1e-12;
  int max_polish_changes = -1;  // working-set changes; −1 means 3n + 10
};

// Residuals r = [√γ W_v (B u − τ); W^½ (u − u_p)] (W = W_u²·diag(w) with eq. 32's fault priority),
// parameter bounds u̲ ≤ u ≤ ū, Ceres' trust-region solver with a dense QR, then (options.polish)
// an active-set polish in plain Eigen from the bounds Ceres' answer lies on, which ends only at
// a point meeting the WLS KKT conditions; otherwise the status is kMaxIterations. Allocates on
// every call (Ceres builds its problem), so it declares allocation_free = false.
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
