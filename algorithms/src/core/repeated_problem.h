// Whether this cycle's problem is the last cycle's again, byte for byte: the float warm
// starts resume their working set only then (active_set_wls_f32.cpp, active_set_sls_f32.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>

#include "ftalloc/problem.h"

namespace ftalloc {

class RepeatedProblem {
 public:
  // True when `problem` has the actuators (EffectiveProblem::actuators_id), τ, bounds, demand
  // weights and γ of the last problem passed here; remembers it. Sized on the first call with
  // given dimensions, allocation-free after.
  bool SameAsLast(const EffectiveProblem& problem) {
    const bool same = has_last_ && problem.actuators_id != 0 && problem.actuators_id == actuators_id_ &&
                      problem.gamma == gamma_ && Same(problem.tau, tau_) && Same(problem.lower, lower_) &&
                      Same(problem.upper, upper_) && Same(problem.demand_weight, demand_weight_);
    actuators_id_ = problem.actuators_id;
    gamma_ = problem.gamma;
    tau_ = problem.tau;
    lower_ = problem.lower;
    upper_ = problem.upper;
    demand_weight_ = problem.demand_weight;
    has_last_ = true;
    return same;
  }
  void Forget() { has_last_ = false; }

 private:
  template <typename A, typename B>
  static bool Same(const A& a, const B& b) {
    return a.size() == b.size() && (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
  }
  bool has_last_ = false;
  std::uint64_t actuators_id_ = 0;
  double gamma_ = 0.0;
  Eigen::VectorXd tau_, lower_, upper_, demand_weight_;
};

}  // namespace ftalloc
