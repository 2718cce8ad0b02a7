// The inverse weights of the WLS objective of a problem, d = W⁻¹ with W = W_u²·diag(w) (eq. 32's
// fault priority, in the overflow-free inverse form EffectiveProblem::inverse_weight) and c = 1/(γ W_v²), formed again only when what
// they are formed from changes: the actuators (EffectiveProblem::actuators_id), γ or W_v. A
// control loop re-sends the same vehicle with a new τ; then neither is formed again, and key()
// names the unchanged B, d and c for BasicBoxActiveSet::NameNextProblem, which then need not
// compare their bytes every cycle.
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
  // Non-zero when problem.actuators_id is: the same key for two calls means the same bytes of
  // problem.B, d and c (a new key each time they are formed); 0 for a problem made otherwise.
  std::uint64_t key() const { return key_; }

 private:
  bool hold_overflowing_effort_;
  Eigen::VectorXd d_, c_;
  Eigen::VectorXd demand_weight_;  // m, W_v of c_
  double gamma_ = 0.0;             // γ of c_
  std::uint64_t actuators_id_ = 0;  // of d_ (0: none formed, or an unnamed problem)
  std::uint64_t formed_ = 0;        // how many times d and c were formed
  std::uint64_t key_ = 0;
};

}  // namespace ftalloc
