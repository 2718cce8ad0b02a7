// The exact allocators: active-set WLS (cold and warm-started), MIN-NORM / SLS, and the
// paper's two-stage pseudo-inverse + QP correction (eqs. 39–42).
#pragma once

#include <limits>
#include <type_traits>

#include "ftalloc/allocators.h"
#include "ftalloc/allocator.h"
#include "demand_met.h"
#include "box_active_set.h"
#include "cold.h"
#include "repeated_problem.h"
#include "float_boundary.h"
#include "sls_solver.h"
#include "wls_weights.h"

namespace ftalloc {

// Härkegård's WLS, min (u − u_p)ᵀW(u − u_p) + γ‖W_v(Bu − τ)‖² over the box, W = W_u²·diag(w)
// (eq. 32), by BoxActiveSet. Cold: every call from clamp(u_p), all free. Warm: from the previous
// solution and working set (projected onto the new bounds), keeping S's factor while B, weights
// and working set stay. Float: through FloatBoundary, τ_achieved and status in double; its warm
// start resumes only a repeated problem (docs/float32.md).
template <typename Scalar>
class BasicActiveSetWlsAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit BasicActiveSetWlsAllocator(WarmStart warm_start = WarmStart::kCold,
                                                   ActiveSetWlsOptions options = ActiveSetWlsOptionsFor<Scalar>());
  FTALLOC_COLD ~BasicActiveSetWlsAllocator() override;
  std::string_view name() const noexcept override;
  std::string_view summary() const noexcept override;
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override { has_start_ = false; }

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  WarmStart warm_start_;
  ActiveSetWlsOptions options_;
  BasicBoxActiveSet<Scalar> solver_;
  WlsWeights weights_{std::is_same_v<Scalar, double>};  // d = ω/w_u², c = 1/(γ w_v²)
  Eigen::VectorXd u_;                        // the iterate, kept between calls when warm
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
  RepeatedProblem repeated_;  // float: a warm start resumes only the same problem again
  bool has_start_ = false;
  Eigen::VectorXd representable_tau_;        // τ, the axes whose γ(w_v τ)² overflows clamped
  bool demand_clamped_ = false;              // the last call needed it: clamp first this time
  // Scalar = float only: the normalised problem, the float iterate and the multipliers in double.
  FloatBoundary boundary_;
  typename ScalarTypes<Scalar>::Vector scaled_u_;
  AxisVector demand_multiplier_;
  Eigen::VectorXd bound_multiplier_;
};

template <> Status BasicActiveSetWlsAllocator<double>::DoAllocate(const EffectiveProblem&, Solution*);
template <> Status BasicActiveSetWlsAllocator<float>::DoAllocate(const EffectiveProblem&, Solution*);
extern template class BasicActiveSetWlsAllocator<double>;
extern template class BasicActiveSetWlsAllocator<float>;
using ActiveSetWlsAllocator = BasicActiveSetWlsAllocator<double>;

// MIN-NORM, min ½(u − u_p)ᵀW(u − u_p) s.t. Bu = τ and the box (W = W_u²·diag(w), problem.h),
// through SlsSolver: when τ is unattainable it returns the SLS answer (closest
// attainable τ, then least weighted norm) with status best-effort. Registered three times:
// "active-set-min-norm" and "warm-active-set-min-norm" (what it solves when τ is attainable)
// and "active-set-sls". Scalar = float: the "-f32" names, through FloatBoundary as the WLS one
// (active_set_sls_f32.cpp), whose warm start resumes only a repeated problem.
template <typename Scalar>
class BasicActiveSetSlsAllocator final : public Allocator {
 public:
  FTALLOC_COLD BasicActiveSetSlsAllocator(ProblemClass declared, WarmStart warm_start,
                                          ActiveSetSlsOptions options = ActiveSetSlsOptionsFor<Scalar>());
  FTALLOC_COLD ~BasicActiveSetSlsAllocator() override;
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
  BasicSlsSolver<Scalar> solver_;
  Eigen::VectorXd u_;
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;
  RepeatedProblem repeated_;  // float: a warm start resumes only the same problem again
  bool has_start_ = false;
  // Scalar = float only: the normalised problem, the float iterate and the multipliers in double.
  FloatBoundary boundary_;
  typename ScalarTypes<Scalar>::Vector scaled_u_;
  AxisVector demand_multiplier_;
  Eigen::VectorXd bound_multiplier_;
};

template <> Status BasicActiveSetSlsAllocator<double>::DoAllocate(const EffectiveProblem&, Solution*);
template <> Status BasicActiveSetSlsAllocator<float>::DoAllocate(const EffectiveProblem&, Solution*);
extern template class BasicActiveSetSlsAllocator<double>;
extern template class BasicActiveSetSlsAllocator<float>;
using ActiveSetSlsAllocator = BasicActiveSetSlsAllocator<double>;

}  // namespace ftalloc
