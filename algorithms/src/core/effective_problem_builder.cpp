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

// Failed (f = 0) or stuck: no longer free, its command written by Allocator::allocate().
bool Removed(const ActuatorHealth& h) { return h.effectiveness == 0.0 || h.stuck.has_value(); }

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
  static constexpr double kNoDemand[kMaxAxes] = {};  // τ = 0 without a temporary vector
  UpdateDemand(p.tau.size() == p.B.rows() ? p.tau.data() : kNoDemand, p.previous_command);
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
  BuildColumns();  // the boxes and weights do not depend on B
}

void EffectiveProblemBuilder::ReplaceHealth(const std::vector<ActuatorHealth>& health) {
  input_health_ = health;  // same size: no allocation
  input_all_healthy_ = AllHealthy(input_health_);
  BuildActuators();
}

// The actuators' side from the stored inputs, under a new actuators_id; the demand side
// (UpdateDemand) is left to the caller.
void EffectiveProblemBuilder::BuildActuators() {
  const Eigen::Index m = input_B_.rows();
  const Eigen::Index n = input_B_.cols();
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
  BuildBoxes();
  e.gamma = input_gamma_;
  for (Eigen::Index i = 0; i < m; ++i) e.demand_weight[i] = input_demand_weight_[i];
  BuildColumns();
}

// Per actuator, what the health, bounds and weights make of it: removed or free, its faulted
// box, u_p and W⁻¹, or its removed command.
void EffectiveProblemBuilder::BuildBoxes() {
  EffectiveProblem& e = effective_;
  e.free_count = 0;
  for (Eigen::Index j = 0; j < e.free.size(); ++j) {
    const ActuatorHealth& h = input_health_[static_cast<std::size_t>(j)];
    const double lower = h.range * input_lower_[j];  // eq. 33: range shrinks to (1 − s)
    const double upper = h.range * input_upper_[j];
    const double user_weight = input_actuator_weight_[j];
    e.actuator_weight[j] = user_weight;
    if (Removed(h)) {  // failed (f = 0, no column) or stuck
      removed_command_[j] = h.effectiveness != 0.0 ? *h.stuck : std::clamp(0.0, lower, upper);
      e.lower[j] = e.upper[j] = e.preferred[j] = e.inverse_weight[j] = 0.0;
      position_lower_[j] = position_upper_[j] = 0.0;
      e.free[j] = false;
      continue;
    }
    e.lower[j] = position_lower_[j] = lower;
    e.upper[j] = position_upper_[j] = upper;
    e.preferred[j] = input_preferred_[j];
    // W⁻¹ of eq. 37 with W = W_u²·diag(w), w = exp(1/f − 1) (eq. 32): ω/w_u², never overflowing.
    e.inverse_weight[j] = InverseFaultWeight(h.effectiveness) / (user_weight * user_weight);
    e.free[j] = true;
    ++e.free_count;
  }
}

// What B makes of the actuators (BuildBoxes() first): the model and effective B, the stuck
// actuators' force, the reach of each axis and of all, the axes no free actuator acts on; and a
// new actuators_id. One pass per column over raw storage (m ≤ 6): Eigen's column expressions
// cost more than the arithmetic here; every entry is formed as they would, in the same order.
void EffectiveProblemBuilder::BuildColumns() {
  EffectiveProblem& e = effective_;
  const Eigen::Index m = input_B_.rows();
  const Eigen::Index n = input_B_.cols();
  built_ = false;
  e.actuators_id = 0;
  stuck_force_.setZero(m);
  axis_reach_.setZero(m);
  const bool effectiveness_aware = input_fault_model_ == FaultModel::kEffectivenessAware;
  double actuator_scale = 0.0;
  std::uint64_t reached_axes = 0;  // bit i: some free actuator's column has b_ij ≠ 0
  double* axis_reach = axis_reach_.data();
  double* stuck_force = stuck_force_.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    const ActuatorHealth& h = input_health_[static_cast<std::size_t>(j)];
    const bool failed = h.effectiveness == 0.0;
    const bool stuck = !failed && h.stuck.has_value();
    const bool removed = failed || stuck;
    // The actuator's real effect under the fault model: B_j·f (effectiveness-aware) or B_j.
    const double column_scale = failed ? 0.0 : (effectiveness_aware ? h.effectiveness : 1.0);
    // |u_j| at most: the stuck or failed command, else the larger bound.
    const double reach = removed ? std::abs(removed_command_[j])
                                 : std::max(std::abs(position_lower_[j]), std::abs(position_upper_[j]));
    const double* column = input_B_.data() + j * m;
    double* model_column = model_B_.data() + j * m;
    double* effective_column = e.B.data() + j * m;
    double column_max = 0.0;  // ‖(model B)_j‖∞
    for (Eigen::Index i = 0; i < m; ++i) {
      const double entry = column[i] * column_scale;
      model_column[i] = entry;
      effective_column[i] = removed ? 0.0 : entry;
      if (stuck) stuck_force[i] += entry * *h.stuck;  // its contribution moves into τ
      if (!removed && entry != 0.0 && i < 64) reached_axes |= std::uint64_t{1} << i;
      column_max = std::max(column_max, std::abs(entry));
      axis_reach[i] += std::abs(entry) * reach;
    }
    actuator_scale += column_max * reach;
  }
  actuator_scale_ = actuator_scale;
  const std::uint64_t axes_bits = m >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1;
  e.unreachable_axes = axes_bits & ~reached_axes;  // rows of the effective B exactly zero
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
  UpdateDemand(demand.data(), previous_command);
}

void EffectiveProblemBuilder::UpdateDemand(const double* tau, const Eigen::VectorXd& previous_command) {
  // Written out (m ≤ 6): Eigen's expression machinery costs more than the arithmetic here.
  EffectiveProblem& e = effective_;
  const Eigen::Index m = e.tau.size();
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
