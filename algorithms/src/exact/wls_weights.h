// The inverse weights of the WLS objective of a problem, d = W⁻¹ with W = W_u²·diag(w) (eq. 32's
// fault priority, in the overflow-free inverse form EffectiveProblem::inverse_weight) and
// c = 1/(γ W_v²), formed again only when EffectiveProblem::actuators_id changes (it names W, W_v
// and γ too). A control loop re-sends the same vehicle with a new τ: neither is formed again.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "ftalloc/problem.h"

namespace ftalloc {

class WlsWeights {
 public:
  // hold_overflowing_effort: d = 0 (held at u_p) for an actuator whose effort W·x² over its
  // farthest move x would overflow a double (wls_weights.cpp). The float allocators normalise
  // commands first (FloatBoundary), so theirs is false.
  explicit WlsWeights(bool hold_overflowing_effort = true) : hold_overflowing_effort_(hold_overflowing_effort) {}
  // Forms d and c for `problem` unless they are those of the last call's problem. Allocates
  // only when m or n change.
  void Update(const EffectiveProblem& problem);

  const Eigen::VectorXd& d() const { return d_; }  // n
  const Eigen::VectorXd& c() const { return c_; }  // m

 private:
  bool hold_overflowing_effort_;
  Eigen::VectorXd d_, c_;
  std::uint64_t actuators_id_ = 0;  // of d_ and c_ (0: none formed, or an unnamed problem)
};

namespace internal {

// τ with every axis whose γ(w_v,i τ_i)² exceeds DBL_MAX·2⁻⁵² clamped there, into `tau` (sized
// m; untouched if none): the WLS terms then stay finite. Returns the first clamped axis, or −1.
int ClampUnrepresentableDemand(const EffectiveProblem& problem, Eigen::VectorXd& tau);

}  // namespace internal
}  // namespace ftalloc
