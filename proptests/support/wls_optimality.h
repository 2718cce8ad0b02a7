// WLS optimality certified from an answer u alone, without an oracle, per actuator: the checks
// of the exact suites (exact_kkt_properties.cpp) on active-set-wls, shared with the peers'
// (peers/tests/peer_exact_properties.cpp), each caller giving its relative tolerance.
//
// g = W(u − u_p) + γBᵀW_v²(Bu − τ) is half the WLS gradient. Scale-aware: g_j / H_jj, with
// H_jj = W_j + γ Σ_i w_v,i² b_ij² the curvature along u_j, is the Newton correction to u_j, so
// |g_j| ≤ relative · H_jj · (ū_j − u̲_j) says u_j is optimal to `relative` of its range. (The
// multipliers themselves are of size γ·|residual| and carry the Schur complement's
// conditioning, up to γ|B|²; u does not.) At a bound, g has the multiplier's sign.
#pragma once

#include <rapidcheck.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "ftalloc/allocator.h"
#include "oracle.h"
#include "random_problems.h"
#include "small_problems.h"

namespace ftalloc::proptest {

// On a small problem, in double: stationary inside, the right sign at a bound, and the reported
// bound multiplier equal to g within the same tolerance. True when some u_j is at a bound.
inline bool AssertWlsKkt(const oracle::OracleProblem& p, const Solution& s, double relative) {
  const Eigen::VectorXd weight = EffortWeightInDouble(p);
  const Eigen::VectorXd g = weight.cwiseProduct(s.u - p.preferred) +
                            p.gamma * p.B.transpose() * p.demand_weight.cwiseAbs2().cwiseProduct(p.B * s.u - p.tau);
  const Eigen::VectorXd curvature = weight + p.gamma * p.B.cwiseAbs2().transpose() * p.demand_weight.cwiseAbs2();
  bool saturated = false;
  for (int j = 0; j < s.u.size(); ++j) {
    const double tolerance = relative * curvature[j] * (p.upper[j] - p.lower[j]);
    const bool at_lower = s.u[j] == p.lower[j], at_upper = s.u[j] == p.upper[j];
    saturated = saturated || at_lower || at_upper;
    RC_LOG() << "  u[" << j << "] = " << s.u[j] << ", g = " << g[j] << ", tolerance " << tolerance << "\n";
    if (!at_lower && !at_upper) RC_ASSERT(std::abs(g[j]) <= tolerance);  // stationary inside
    if (at_lower && !at_upper) RC_ASSERT(g[j] >= -tolerance);             // μ̲ ≥ 0
    if (at_upper && !at_lower) RC_ASSERT(g[j] <= tolerance);              // μ̄ ≥ 0
    RC_ASSERT(std::abs(s.bound_multiplier[j] - g[j]) <= tolerance);      // reported g agrees
  }
  return saturated;
}

// On a generated problem with faults, in long double: the objective is (u − u_p)ᵀW(u − u_p) +
// γ‖W_v(B u − τ)‖² over the fault-adjusted box, with B the model B with removed columns
// dropped, τ less the stuck actuators' force, and W_j = w_u,j² exp(1/f_j − 1) (eq. 32) — about
// 1e300 for f = 0.0014, representable in long double, so a weight-immobile actuator must sit
// at u_p (and one of infinite weight, f ≲ 8.8e-5, exactly there).
class LongDoubleWls {
 public:
  using Long = long double;

  explicit LongDoubleWls(const Problem& p)
      : p_(p), B_(test::FreeB(p).cast<Long>()), tau_(test::FreeDemand(p).cast<Long>()) {
    const int m = p.axes(), n = p.actuators();
    test::AdjustedBounds(p, &lower_, &upper_);
    demand_weight2_.resize(m);
    weight2_.resize(n);
    preferred_.resize(n);
    for (int i = 0; i < m; ++i) {
      demand_weight2_[i] = p.demand_weight.size() == 0 ? 1.0L : Long(p.demand_weight[i]) * p.demand_weight[i];
    }
    for (int j = 0; j < n; ++j) {
      const Long user = p.actuator_weight.size() == 0 ? 1.0L : Long(p.actuator_weight[j]);
      const Long f = test::HealthOf(p, j).effectiveness;
      weight2_[j] = test::IsRemoved(p, j) ? 0.0L : user * user * std::exp(1.0L / f - 1.0L);
      preferred_[j] = p.preferred.size() == 0 ? 0.0L : Long(p.preferred[j]);
    }
  }

  void AssertStationary(const Solution& s, Long relative) const {
    const Eigen::Matrix<Long, Eigen::Dynamic, 1> u = s.u.cast<Long>();
    const Eigen::Matrix<Long, Eigen::Dynamic, 1> residual = demand_weight2_.cwiseProduct(B_ * u - tau_);
    for (int j = 0; j < p_.actuators(); ++j) {
      if (test::IsRemoved(p_, j) || lower_[j] == upper_[j]) continue;
      const Long pull = Long(p_.gamma) * B_.col(j).dot(residual);
      const Long curvature = weight2_[j] + Long(p_.gamma) * B_.col(j).cwiseAbs2().dot(demand_weight2_);
      const Long tolerance = relative * curvature * (Long(upper_[j]) - Long(lower_[j]));
      if (std::isinf(weight2_[j])) {  // infinite weight: held at u_p
        RC_ASSERT(s.u[j] == std::clamp(static_cast<double>(preferred_[j]), lower_[j], upper_[j]));
        continue;
      }
      const Long gradient = weight2_[j] * (u[j] - preferred_[j]) + pull;
      const bool at_lower = s.u[j] == lower_[j], at_upper = s.u[j] == upper_[j];
      RC_LOG() << "  u[" << j << "] = " << s.u[j] << ", g = " << static_cast<double>(gradient) << ", tolerance "
               << static_cast<double>(tolerance) << "\n";
      if (!at_lower && !at_upper) RC_ASSERT(std::abs(gradient) <= tolerance);
      if (at_lower) RC_ASSERT(gradient >= -tolerance);
      if (at_upper) RC_ASSERT(gradient <= tolerance);
    }
  }

 private:
  const Problem& p_;
  Eigen::Matrix<Long, Eigen::Dynamic, Eigen::Dynamic> B_;
  Eigen::Matrix<Long, Eigen::Dynamic, 1> tau_, demand_weight2_, weight2_, preferred_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace ftalloc::proptest
