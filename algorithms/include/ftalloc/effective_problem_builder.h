// Applies the fault model (eqs. 31–33) to a validated Problem, into reusable storage.
#pragma once

#include <cstdint>
#include <vector>

#include "ftalloc/problem.h"

namespace ftalloc {

class EffectiveProblemBuilder {
 public:
  // Fills `effective()` from `problem`, which must have passed ValidateProblem() (its τ may be
  // empty: then 0 until UpdateDemand()). Allocates only when the dimensions differ from the
  // previous call.
  void Build(const Problem& problem);

  // True when everything but the demand and the previous command — B, bounds, preferred,
  // actuator weights, health, fault model, rate limits, W_v and γ — equals the input of the last
  // Build(), value for value (NaN never equals): then the problem keeps its actuators_id and
  // UpdateDemand() is all a new cycle needs, the control-loop case of a fixed vehicle.
  bool SameActuators(const Problem& problem) const;
  // Refreshes what depends on τ after a Build(): τ less the stuck actuators' force, the force
  // scale — O(m) — and, with rate limits, the bounds from the previous command (the rate box ∩
  // the position box, Problem::rate_limit), O(n). τ: m entries; previous_command: n entries
  // when the built problem has rate limits, else unread. Both validated finite.
  void UpdateDemand(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command);
  // The same from a problem with SameActuators(problem).
  void UpdateDemand(const Problem& problem) { UpdateDemand(problem.tau, problem.previous_command); }

  // The per-cycle changes (Allocator::set_effectiveness, set_health): replace one input of the
  // last Build() — B (m×n, finite) or the health (n entries, validated against the bounds) —
  // and rebuild the actuators' side under a new actuators_id, without allocating. The demand
  // side waits for the next UpdateDemand().
  void ReplaceEffectiveness(const Eigen::MatrixXd& B);
  void ReplaceHealth(const std::vector<ActuatorHealth>& health);

  // The last Build()'s bounds and whether it had rate limits, as given (before faults).
  const Eigen::VectorXd& input_lower() const { return input_lower_; }
  const Eigen::VectorXd& input_upper() const { return input_upper_; }
  bool has_rate_limits() const { return input_has_rate_limits_; }

  const EffectiveProblem& effective() const { return effective_; }
  // n: the position box after faults (range · bounds), before the rate box; [0, 0] if removed.
  const Eigen::VectorXd& position_lower() const { return position_lower_; }
  const Eigen::VectorXd& position_upper() const { return position_upper_; }
  // m×n: the generalized force per unit command each actuator really has under the fault
  // model, stuck actuators included, failed ones zero. τ_achieved = model_B() · u.
  const Eigen::MatrixXd& model_B() const { return model_B_; }
  // n: the command Allocator::allocate() writes for a removed actuator (stuck value, or 0
  // clamped into the bounds for a failed one); meaningful where !effective().free.
  const Eigen::VectorXd& removed_command() const { return removed_command_; }

 private:
  void UpdateDemand(const double* tau, const Eigen::VectorXd& previous_command);  // τ: m entries
  void StoreInputs(const Problem& problem);
  void BuildActuators();
  void BuildBoxes();
  void BuildColumns();
  void ApplyRateBox(const Eigen::VectorXd& previous_command);

  EffectiveProblem effective_;
  Eigen::MatrixXd model_B_;
  Eigen::VectorXd position_lower_, position_upper_;  // n, range · bounds
  Eigen::VectorXd removed_command_;
  // The last Build()'s input (with the per-cycle changes since), for SameActuators() and the
  // rebuilds.
  Eigen::MatrixXd input_B_;
  Eigen::VectorXd input_lower_, input_upper_, input_preferred_, input_actuator_weight_;
  std::vector<ActuatorHealth> input_health_;
  FaultModel input_fault_model_ = FaultModel::kEffectivenessAware;
  Eigen::VectorXd input_rate_limit_;  // n; meaningful when input_has_rate_limits_
  Eigen::VectorXd input_demand_weight_;  // m; ones where W_v was left out
  double input_gamma_ = 0.0;
  bool input_has_rate_limits_ = false;
  double input_cycle_time_ = 0.0;
  // SameActuators() against a caller who leaves health, preferred or actuator weights empty
  // compares with constants; whether the filled-in copies equal them is known at Build().
  bool input_all_healthy_ = true;
  bool input_preferred_zero_ = true;
  bool input_weight_one_ = true;
  bool input_demand_weight_one_ = true;
  bool built_ = false;
  AxisVector stuck_force_;     // m, Σ_stuck (model B)_j · stuck_j, taken out of τ
  double actuator_scale_ = 0;  // force_scale less ‖τ‖∞
  AxisVector axis_reach_;      // m, axis_force_scale less |τ_i|
};

}  // namespace ftalloc
