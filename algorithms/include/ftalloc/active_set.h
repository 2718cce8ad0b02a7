// The exact allocators: active-set WLS (cold and warm-started), MIN-NORM / SLS, and the
// paper's two-stage pseudo-inverse + QP correction (eqs. 39–42).
#pragma once

#include "ftalloc/allocator.h"
#include "ftalloc/box_active_set.h"
#include "ftalloc/sls_solver.h"
#include "ftalloc/weighted_pseudo_inverse.h"

namespace ftalloc {

// Whether an allocator keeps its working set, iterate and factor between calls.
enum class WarmStart { kCold, kWarm };

struct ActiveSetWlsOptions {
  BoxActiveSetOptions active_set;
  // Status exact when B u = τ to this (see AllocatorTraits::demand_tolerance). An attainable τ
  // leaves a WLS residual of about ‖W_v⁻¹‖² / (γ σ²), σ the smallest singular value of
  // B D^{-1/2}: 1e-5 of force_scale covers γ = 1e6 down to σ² ≈ 0.1.
  double demand_tolerance = 1e-5;
};

// Härkegård's WLS, min ‖W_u(u − u_p)‖² + γ‖W_v(Bu − τ)‖² over the box, with the fault weights
// of eq. 32 in W_u, by BoxActiveSet. Cold: starts every call from clamp(u_p) with every actuator
// free. Warm: starts from the previous call's solution and working set (projected onto the new
// bounds) and keeps the factor of S while B, weights and working set are unchanged.
class ActiveSetWlsAllocator final : public Allocator {
 public:
  explicit ActiveSetWlsAllocator(WarmStart warm_start = WarmStart::kCold, ActiveSetWlsOptions options = {});
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override { has_start_ = false; }

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  WarmStart warm_start_;
  ActiveSetWlsOptions options_;
  BoxActiveSet solver_;
  Eigen::VectorXd inverse_actuator_weight_;  // n, d = (ω/w_u)²: D = W_u² with fault weights
  Eigen::VectorXd inverse_demand_weight_;    // m, c = 1/(γ w_v²)
  Eigen::VectorXd u_;                        // the iterate, kept between calls when warm
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
  bool has_start_ = false;
};

struct ActiveSetSlsOptions {
  SlsOptions sls;
  double demand_tolerance = 1e-9;  // status exact when τ is met to this
};

// MIN-NORM, min ½(u − u_p)ᵀW_u(u − u_p) s.t. Bu = τ and the box (W_u with the fault weights of
// eq. 32), through SlsSolver: when τ is unattainable it returns the SLS answer (closest
// attainable τ, then least weighted norm) with status best-effort. Registered three times:
// "active-set-min-norm" and "warm-active-set-min-norm" (what it solves when τ is attainable)
// and "active-set-sls".
class ActiveSetSlsAllocator final : public Allocator {
 public:
  ActiveSetSlsAllocator(ProblemClass declared, WarmStart warm_start, ActiveSetSlsOptions options = {});
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override { has_start_ = false; }

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  ProblemClass declared_;
  WarmStart warm_start_;
  ActiveSetSlsOptions options_;
  SlsSolver solver_;
  Eigen::VectorXd u_;
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
  bool has_start_ = false;
};

// The paper's two-stage method (eqs. 37–42): T = u_p + B⁺(τ − Bu_p) with the fault-weighted B⁺
// of eq. 37; T_sat = sat(T) (eq. 38); then the correction M of
//   min ½ Mᵀ W M  s.t.  B M = τ − B T_sat,  u̲ − T_sat ≤ M ≤ ū − T_sat  (eqs. 39–42)
// by SlsSolver, u = T_sat + M. We read the garbled eq. 40 as this equality and the objective as
// weighted by the same fault weights W as eq. 37 (the paper's W = I when healthy). B(T + M) = τ
// whenever the correction problem is feasible; otherwise M is its SLS answer (best-effort).
// Not MIN-NORM optimal in general (it minimises ‖M‖, not ‖u‖): a heuristic.
class PseudoInverseQpAllocator final : public Allocator {
 public:
  explicit PseudoInverseQpAllocator(ActiveSetSlsOptions options = {});
  std::string_view name() const noexcept override { return "pseudo-inverse-qp"; }
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  ActiveSetSlsOptions options_;
  WeightedPseudoInverse pseudo_inverse_;
  SlsSolver correction_solver_;
  Eigen::VectorXd residual_;                       // m
  Eigen::VectorXd saturated_;                      // n, T_sat
  Eigen::VectorXd correction_tau_;                 // m, τ − B T_sat
  Eigen::VectorXd correction_lower_, correction_upper_, correction_preferred_;  // n
  Eigen::VectorXd correction_command_;             // n, M
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
};

}  // namespace ftalloc
