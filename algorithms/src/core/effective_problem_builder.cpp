#include "ftalloc/effective_problem_builder.h"

#include "small_kernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace ftalloc {

namespace {

bool EqualHealth(const ActuatorHealth& a, const ActuatorHealth& b) {
  return a.effectiveness == b.effectiveness && a.range == b.range && a.stuck == b.stuck;
}

bool AllHealthy(const std::vector<ActuatorHealth>& health) {
  const ActuatorHealth healthy;
  return std::all_of(health.begin(), health.end(), [&healthy](const ActuatorHealth& h) { return EqualHealth(h, healthy); });
}

// EffectiveProblem::actuators_id: process-wide, so that no two builders hand out the same id.
std::atomic<std::uint64_t> next_actuators_id{1};

}  // namespace

void EffectiveProblemBuilder::Build(const Problem& p) {
  // Until this Build() completes (a resize may throw), nothing built before may be reused:
  // SameActuators() fails and no cache keyed on the id matches.
  built_ = false;
  effective_.actuators_id = 0;
  StoreInputs(p);
  BuildActuators();
  if (p.tau.size() == p.B.rows()) {
    UpdateDemand(p.tau, p.previous_command);
  } else {
    UpdateDemand(Eigen::VectorXd::Zero(p.B.rows()), p.previous_command);
  }
}

void EffectiveProblemBuilder::StoreInputs(const Problem& p) {
  const Eigen::Index m = p.B.rows();
  const Eigen::Index n = p.B.cols();
  // Optional fields are kept filled in (u_p = 0, W_u = 1, healthy), so the copies keep their
  // size whatever the caller leaves empty, and allocate only when n changes.
  const ActuatorHealth healthy;
  input_B_ = p.B;
  input_lower_ = p.lower;
  input_upper_ = p.upper;
  input_preferred_.resize(n);
  input_actuator_weight_.resize(n);
  input_health_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    input_preferred_[j] = p.preferred.size() == n ? p.preferred[j] : 0.0;
    input_actuator_weight_[j] = p.actuator_weight.size() == n ? p.actuator_weight[j] : 1.0;
    input_health_[static_cast<std::size_t>(j)] = p.health.empty() ? healthy : p.health[static_cast<std::size_t>(j)];
  }
  input_all_healthy_ = AllHealthy(input_health_);
  input_preferred_zero_ = (input_preferred_.array() == 0.0).all();
  input_weight_one_ = (input_actuator_weight_.array() == 1.0).all();
  input_fault_model_ = p.fault_model;
  // Kept at size n whether or not rate limits are given, so toggling them does not allocate.
  input_has_rate_limits_ = p.has_rate_limits();
  input_rate_limit_.resize(n);
  if (input_has_rate_limits_) input_rate_limit_ = p.rate_limit;
  input_cycle_time_ = p.cycle_time;
  input_demand_weight_one_ = p.demand_weight.size() == 0 || (p.demand_weight.array() == 1.0).all();
  input_demand_weight_.setOnes(m);
  if (p.demand_weight.size() == m) input_demand_weight_ = p.demand_weight;
  input_gamma_ = p.gamma;
}

void EffectiveProblemBuilder::ReplaceEffectiveness(const Eigen::MatrixXd& B) {
  input_B_ = B;  // same size: no allocation
  BuildActuators();
}

void EffectiveProblemBuilder::ReplaceHealth(const std::vector<ActuatorHealth>& health) {
  input_health_ = health;  // same size: no allocation
  input_all_healthy_ = AllHealthy(input_health_);
  BuildActuators();
}

// The actuators' side from the stored inputs, under a new actuators_id; the demand side
// (UpdateDemand) is left to the caller.
void EffectiveProblemBuilder::BuildActuators() {
  const Eigen::MatrixXd& B = input_B_;
  const Eigen::Index m = B.rows();
  const Eigen::Index n = B.cols();
  EffectiveProblem& e = effective_;
  built_ = false;
  e.actuators_id = 0;
  // resize() to the current size is a no-op, so this allocates only when m or n change.
  e.B.resize(m, n);
  model_B_.resize(m, n);
  e.tau.resize(m);
  e.demand_weight.resize(m);
  for (Eigen::VectorXd* v : {&e.lower, &e.upper, &e.preferred, &e.actuator_weight,
                             &e.inverse_weight, &removed_command_, &position_lower_, &position_upper_}) {
    v->resize(n);
  }
  e.free.resize(n);

  stuck_force_.setZero(m);
  axis_reach_.setZero(m);
  const bool effectiveness_aware = input_fault_model_ == FaultModel::kEffectivenessAware;
  e.free_count = 0;
  double actuator_scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const ActuatorHealth& h = input_health_[static_cast<std::size_t>(j)];
    const bool failed = h.effectiveness == 0.0;  // f = 0 removes the actuator (no column)
    const bool stuck = !failed && h.stuck.has_value();
    // The actuator's real effect under the fault model: B_j·f (effectiveness-aware) or B_j.
    const double column_scale = failed ? 0.0 : (effectiveness_aware ? h.effectiveness : 1.0);
    model_B_.col(j) = B.col(j) * column_scale;
    const double lower = h.range * input_lower_[j];  // eq. 33: range shrinks to (1 − s)
    const double upper = h.range * input_upper_[j];
    const double user_weight = input_actuator_weight_[j];
    e.actuator_weight[j] = user_weight;
    if (failed || stuck) {
      removed_command_[j] = stuck ? *h.stuck : std::clamp(0.0, lower, upper);
      if (stuck) stuck_force_ += model_B_.col(j) * *h.stuck;  // its contribution moves into τ
      e.B.col(j).setZero();
      e.lower[j] = e.upper[j] = e.preferred[j] = e.inverse_weight[j] = 0.0;
      position_lower_[j] = position_upper_[j] = 0.0;
      e.free[j] = false;
      actuator_scale += model_B_.col(j).lpNorm<Eigen::Infinity>() * std::abs(removed_command_[j]);
      axis_reach_ += model_B_.col(j).cwiseAbs() * std::abs(removed_command_[j]);
      continue;
    }
    e.B.col(j) = model_B_.col(j);
    e.lower[j] = position_lower_[j] = lower;
    e.upper[j] = position_upper_[j] = upper;
    e.preferred[j] = input_preferred_[j];
    // W⁻¹ of eq. 37 with W = W_u²·diag(w), w = exp(1/f − 1) (eq. 32): ω/w_u², never overflowing.
    e.inverse_weight[j] = InverseFaultWeight(h.effectiveness) / (user_weight * user_weight);
    e.free[j] = true;
    ++e.free_count;
    const double reach = std::max(std::abs(lower), std::abs(upper));
    actuator_scale += model_B_.col(j).lpNorm<Eigen::Infinity>() * reach;
    axis_reach_ += model_B_.col(j).cwiseAbs() * reach;
  }
  actuator_scale_ = actuator_scale;

  e.unreachable_axes = 0;
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(m, 64); ++i) {
    if ((e.B.row(i).array() == 0.0).all()) e.unreachable_axes |= std::uint64_t{1} << i;
  }
  e.gamma = input_gamma_;
  for (Eigen::Index i = 0; i < m; ++i) e.demand_weight[i] = input_demand_weight_[i];
  built_ = true;
  e.actuators_id = next_actuators_id.fetch_add(1, std::memory_order_relaxed);
}

bool EffectiveProblemBuilder::SameActuators(const Problem& p) const {
  // Byte comparison: the stored copies passed validation (finite), so equal bytes are equal
  // values; −0 against +0 only costs a rebuild. Every field the caller gives is compared in
  // full every call (a B changed in place must be seen); only an empty optional field is
  // compared with a flag computed at Build().
  if (!built_ || p.fault_model != input_fault_model_ || !internal::SameBytes(p.B, input_B_)) return false;
  if (p.health.empty()) {
    if (!input_all_healthy_) return false;
  } else {
    if (p.health.size() != input_health_.size()) return false;
    for (std::size_t j = 0; j < p.health.size(); ++j) {
      if (!EqualHealth(p.health[j], input_health_[j])) return false;
    }
  }
  // The previous command changes every cycle: UpdateDemand() applies it; ρ and Δt must match.
  if (p.has_rate_limits() != input_has_rate_limits_ || p.cycle_time != input_cycle_time_ ||
      (input_has_rate_limits_ && !internal::SameBytes(p.rate_limit, input_rate_limit_))) {
    return false;
  }
  if (!internal::SameBytes(p.lower, input_lower_) || !internal::SameBytes(p.upper, input_upper_)) return false;
  if (p.gamma != input_gamma_ || (p.demand_weight.size() == 0 ? !input_demand_weight_one_
                                                              : !internal::SameBytes(p.demand_weight, input_demand_weight_))) {
    return false;
  }
  if (p.preferred.size() == 0 ? !input_preferred_zero_ : !internal::SameBytes(p.preferred, input_preferred_)) {
    return false;
  }
  return p.actuator_weight.size() == 0 ? input_weight_one_
                                       : internal::SameBytes(p.actuator_weight, input_actuator_weight_);
}

void EffectiveProblemBuilder::UpdateDemand(const Eigen::VectorXd& demand, const Eigen::VectorXd& previous_command) {
  // Written out (m ≤ 6): Eigen's expression machinery costs more than the arithmetic here.
  EffectiveProblem& e = effective_;
  const Eigen::Index m = e.tau.size();
  const double* tau = demand.data();
  const double* stuck_force = stuck_force_.data();
  double* effective_tau = e.tau.data();
  double largest = 0.0;  // ‖τ‖∞ (validated finite: the order of the maximum does not matter)
  e.axis_force_scale.resize(m);
  double* axis_scale = e.axis_force_scale.data();
  const double* axis_reach = axis_reach_.data();
  for (Eigen::Index i = 0; i < m; ++i) {
    effective_tau[i] = tau[i] - stuck_force[i];
    largest = std::max(largest, std::abs(tau[i]));
    axis_scale[i] = std::abs(tau[i]) + axis_reach[i];
  }
  e.force_scale = largest + actuator_scale_;
  ApplyRateBox(previous_command);
}

void EffectiveProblemBuilder::ApplyRateBox(const Eigen::VectorXd& previous_command) {
  EffectiveProblem& e = effective_;
  e.rate_pinned_count = 0;
  e.first_rate_pinned = -1;
  if (!input_has_rate_limits_) return;  // BuildActuators() left the position box in e.lower, e.upper
  for (Eigen::Index j = 0; j < e.actuators(); ++j) {
    if (!e.free[j]) continue;  // removed: [0, 0], its command written by allocate()
    // Rate box [u(k−1) − ρΔt, u(k−1) + ρΔt] (ρ in units/s, Δt in s) ∩ position box.
    const double step = input_rate_limit_[j] * input_cycle_time_;
    const double rate_lower = previous_command[j] - step, rate_upper = previous_command[j] + step;
    double lower = std::max(position_lower_[j], rate_lower);
    double upper = std::min(position_upper_[j], rate_upper);
    if (lower > upper) {
      // Empty: u(k−1) is more than ρΔt outside the position box. The position box wins — the
      // command goes to its bound nearest u(k−1), and the actuator's own rate limit does the rest.
      lower = upper = rate_upper < position_lower_[j] ? position_lower_[j] : position_upper_[j];
      if (e.rate_pinned_count++ == 0) e.first_rate_pinned = static_cast<int>(j);
    }
    e.lower[j] = lower;
    e.upper[j] = upper;
  }
}

}  // namespace ftalloc
